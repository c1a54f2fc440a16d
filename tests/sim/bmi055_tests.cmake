strata_add_test(sim_bmi055_emulator_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/bmi055_emulator_test.cpp
  DEPS strata::sim PORTABLE)

strata_add_fuzz_target(fuzz_bmi055 SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_bmi055.cpp DEPS strata::drivers)

strata_add_test(apps_bmi055_device_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/bmi055_device_test.cpp
  DEPS strata::apps PORTABLE)

strata_add_test(estimator_ins_test SOURCES ins/strapdown_test.cpp ins/gyro_rest_calibration_test.cpp
                DEPS strata::estimator strata::sim PORTABLE INCLUDES ${CMAKE_CURRENT_SOURCE_DIR})

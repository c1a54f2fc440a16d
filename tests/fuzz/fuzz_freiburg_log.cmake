strata_add_fuzz_target(fuzz_freiburg_scans SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_freiburg_scans.cpp DEPS strata::estimator)
strata_add_fuzz_target(fuzz_freiburg_odometry SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_freiburg_odometry.cpp
                       DEPS strata::estimator)

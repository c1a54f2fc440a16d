list(APPEND STRATA_ESTIMATOR_SOURCES
  src/ins/gyro_rest_calibration.cpp
  src/ins/imu_preintegrator.cpp
  src/ins/strapdown.cpp)

# estimator/fusion: the delayed fusion horizon (EKF2 pattern) and the IMU-rate output predictor.
list(APPEND STRATA_ESTIMATOR_SOURCES
  src/fusion/delayed_measurement.cpp
  src/fusion/fusion_config.cpp
  src/fusion/planar_pose_observation.cpp)

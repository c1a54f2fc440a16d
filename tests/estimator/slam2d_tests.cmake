# estimator/slam2d: planar lidar SLAM.
strata_add_test(estimator_slam2d_test
  SOURCES slam2d/pose2d_test.cpp
  DEPS strata::estimator PORTABLE)

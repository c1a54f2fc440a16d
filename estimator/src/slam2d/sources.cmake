# estimator/slam2d: planar lidar SLAM — submaps of probability grids, scan matching, loop closure and a
# pose graph (docs/lidar-slam.md).
list(APPEND STRATA_ESTIMATOR_SOURCES)

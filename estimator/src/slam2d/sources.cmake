# estimator/slam2d: planar lidar SLAM — submaps of probability grids, scan matching, loop closure and a
# pose graph (docs/lidar-slam.md).
list(APPEND STRATA_ESTIMATOR_SOURCES
  src/slam2d/branch_and_bound_matcher.cpp
  src/slam2d/correlative_matcher.cpp
  src/slam2d/freiburg_log.cpp
  src/slam2d/grid_refiner.cpp
  src/slam2d/lidar_slam2d.cpp
  src/slam2d/occupancy_render.cpp
  src/slam2d/pose_graph.cpp
  src/slam2d/precomputation_grid.cpp
  src/slam2d/probability_grid.cpp
  src/slam2d/scan_points.cpp
  src/slam2d/submap_store.cpp)

# estimator/slam2d: planar lidar SLAM.
# Real data: the Freiburg benchmark logs (ACES, FR079), where they are checked out next to the project.
set(freiburg2d ${PROJECT_SOURCE_DIR}/../shared/data/freiburg2d)
set(slam2d_data_test)
if(EXISTS ${freiburg2d}/aces.odom.txt)
  set(slam2d_data_test slam2d/freiburg_data_test.cpp)
endif()
strata_add_test(estimator_slam2d_test
  SOURCES slam2d/pose2d_test.cpp slam2d/freiburg_log_test.cpp ${slam2d_data_test} slam2d/grid_matching_test.cpp
          slam2d/lidar_slam2d_test.cpp slam2d/pose_graph_test.cpp
  DEFINITIONS STRATA_FREIBURG2D_DIR="${freiburg2d}"
  DEPS strata::estimator INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} PORTABLE)
strata_add_benchmark(bench_pose_graph SOURCES slam2d/bench_pose_graph.cpp DEPS strata::estimator)
strata_add_benchmark(bench_slam2d SOURCES slam2d/bench_slam2d.cpp DEPS strata::estimator)
if(TARGET bench_slam2d)
  target_include_directories(bench_slam2d PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
if(NOT STRATA_TEST_ONLY_LABELS AND EXISTS ${freiburg2d}/aces.relations)
  add_test(NAME strata_slam2d_aces
           COMMAND ${CMAKE_COMMAND} "-DSTRATA=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:strata>"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/slam2d_aces_work -DDATA=${freiburg2d}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/slam2d/strata_slam2d_freiburg.cmake)
endif()

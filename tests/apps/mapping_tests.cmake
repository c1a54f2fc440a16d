# The daemon's tiled map (issue 7) from the drivers' samples: room (lidar + depth), field (gimbal camera).
strata_add_test(apps_mapping_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/mapping_test.cpp DEPS strata::apps PORTABLE)

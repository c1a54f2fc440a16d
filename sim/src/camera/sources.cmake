list(APPEND STRATA_SIM_CAMERA_SOURCES src/camera/test_pattern_camera.cpp src/camera/world_camera.cpp)

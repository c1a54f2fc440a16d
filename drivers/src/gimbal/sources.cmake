list(APPEND STRATA_DRIVERS_GIMBAL_SOURCES
  src/gimbal/camera_frames.cpp
  src/gimbal/dronecan_transport.cpp
  src/gimbal/gimbal_driver.cpp
  src/gimbal/gimbal_messages.cpp)

list(APPEND STRATA_SIM_RPLIDAR_SOURCES
  src/room.cpp
  src/rplidar/rplidar_emulator.cpp)

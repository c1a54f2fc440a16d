# The device log: recording taps and the replay backend (docs/recording.md, "Device channels").
list(APPEND STRATA_HAL_SOURCES
  src/io_log/io_event.cpp
  src/io_log/io_queue.cpp
  src/io_log/log_feed.cpp
  src/io_log/replay_channel.cpp
  src/io_log/replay_devices.cpp
  src/io_log/tap_devices.cpp)

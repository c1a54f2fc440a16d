list(APPEND STRATA_DRIVERS_GNSS_SOURCES
  src/gnss/gnss_driver.cpp
  src/gnss/ubx_decoder.cpp
  src/gnss/ubx_protocol.cpp)

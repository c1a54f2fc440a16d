list(APPEND STRATA_SIM_GNSS_SOURCES src/gnss/gnss_error_model.cpp src/gnss/ubx_gnss_emulator.cpp)

# Scene mode converts the local ENU frame to WGS84 with GeographicLib (cmake/StrataGeographicLib.cmake).
list(APPEND STRATA_SIM_PRIVATE_DEPS strata::geographiclib)

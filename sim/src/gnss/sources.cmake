list(APPEND STRATA_SIM_GNSS_SOURCES src/gnss/ubx_gnss_emulator.cpp)

list(APPEND STRATA_SIM_D435I_SOURCES src/d435i/d435i_emulator.cpp src/d435i/depth_error_model.cpp)

strata_add_test(sim_rplidar_emulator_test SOURCES room_test.cpp rplidar_emulator_test.cpp
                DEPS strata::sim PORTABLE)

strata_add_test(drivers_d435i_test SOURCES d435i_hid_imu_test.cpp d435i_uvc_test.cpp
                d435i_uvc_control_test.cpp
                DEPS strata::drivers PORTABLE)

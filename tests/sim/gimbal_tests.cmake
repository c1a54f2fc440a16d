strata_add_test(sim_gimbal_test SOURCES gimbal_end_to_end_test.cpp gimbal_camera_frames_test.cpp
                DEPS strata::sim strata::drivers PORTABLE)

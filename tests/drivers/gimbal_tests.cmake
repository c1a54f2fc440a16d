strata_add_test(drivers_gimbal_test
                SOURCES gimbal_transport_test.cpp gimbal_float16_test.cpp gimbal_messages_test.cpp
                DEPS strata::drivers PORTABLE)

strata_add_test(drivers_gnss_test SOURCES gnss_ubx_protocol_test.cpp gnss_ubx_decoder_test.cpp
                DEPS strata::drivers PORTABLE)

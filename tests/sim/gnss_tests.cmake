strata_add_test(sim_gnss_test SOURCES gnss_end_to_end_test.cpp DEPS strata::sim strata::drivers PORTABLE)

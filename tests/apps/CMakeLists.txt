strata_add_test(apps_config_test SOURCES config_test.cpp DEPS strata::apps PORTABLE)
strata_add_test(apps_daemon_test SOURCES daemon_test.cpp DEPS strata::apps PORTABLE)
strata_add_test(apps_sd_notify_test SOURCES sd_notify_test.cpp text_buffer_test.cpp DEPS strata::apps PORTABLE)

# The installed programs, run as a user would run them.
add_test(NAME stratad_rejects_bad_config
         COMMAND ${CMAKE_COMMAND} -DSTRATAD=$<TARGET_FILE:stratad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/stratad_bad_config.cmake)
add_test(NAME strata_config_check_ships_valid_configs
         COMMAND sh -c "$<TARGET_FILE:strata> config check ${PROJECT_SOURCE_DIR}/apps/configs/sim-default.yaml && $<TARGET_FILE:strata> config check ${PROJECT_SOURCE_DIR}/apps/configs/jetson.yaml")
set_tests_properties(stratad_rejects_bad_config strata_config_check_ships_valid_configs PROPERTIES LABELS portable)

strata_add_test(apps_config_test SOURCES config_test.cpp DEPS strata::apps PORTABLE)
strata_add_test(apps_daemon_test SOURCES daemon_test.cpp DEPS strata::apps PORTABLE
                DEFINITIONS STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
strata_add_test(apps_sd_notify_test SOURCES sd_notify_test.cpp text_buffer_test.cpp DEPS strata::apps PORTABLE)
strata_add_test(apps_bmi055_gyro_drdy_test SOURCES bmi055_gyro_drdy_test.cpp DEPS strata::apps PORTABLE)

# The programs, run as a user would run them (under qemu in the aarch64 preset).
if(NOT STRATA_TEST_ONLY_LABELS)
  add_test(NAME stratad_rejects_bad_config
           COMMAND ${CMAKE_COMMAND} "-DSTRATAD=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:stratad>"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/stratad_bad_config.cmake)
  add_test(NAME strata_config_check_sim_default
           COMMAND strata config check ${PROJECT_SOURCE_DIR}/apps/configs/sim-default.yaml)
  add_test(NAME strata_config_check_jetson
           COMMAND strata config check ${PROJECT_SOURCE_DIR}/apps/configs/jetson.yaml)
  add_test(NAME strata_config_check_sim_field_rtk
           COMMAND strata config check ${PROJECT_SOURCE_DIR}/apps/configs/sim-field-rtk.yaml)
  add_test(NAME strata_export_rejects_a_non_map_directory COMMAND strata export ${CMAKE_CURRENT_SOURCE_DIR}
           --to ${CMAKE_CURRENT_BINARY_DIR}/export_work)
  set_tests_properties(strata_export_rejects_a_non_map_directory PROPERTIES
                       PASS_REGULAR_EXPRESSION "map.txt: cannot open \\(not a map directory\\?\\)")
  # strata sim, then strata replay and strata tum on what it wrote.
  add_test(NAME strata_sim_room COMMAND strata sim room --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/room.mcap --duration 1)
  set_tests_properties(strata_sim_room PROPERTIES FIXTURES_SETUP sim_room_log
                       PASS_REGULAR_EXPRESSION "simulated 1.0 s of room into .*; 0 dropped, 0 write errors")
  add_test(NAME strata_replay_room COMMAND strata replay ${CMAKE_CURRENT_BINARY_DIR}/cli_work/room.mcap
           --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/room_replay)
  add_test(NAME strata_tum_room_truth COMMAND strata tum ${CMAKE_CURRENT_BINARY_DIR}/cli_work/room.mcap
           --topic /truth/pose --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/room_truth.tum)
  set_tests_properties(strata_replay_room PROPERTIES FIXTURES_REQUIRED sim_room_log
                       PASS_REGULAR_EXPRESSION "through 3 devices: [0-9]+ data events, [0-9]+ transactions, 0 divergences")
  set_tests_properties(strata_tum_room_truth PROPERTIES FIXTURES_REQUIRED sim_room_log
                       PASS_REGULAR_EXPRESSION "strata tum: 100 poses")
  set_tests_properties(stratad_rejects_bad_config strata_config_check_sim_default strata_config_check_jetson
                       strata_config_check_sim_field_rtk strata_export_rejects_a_non_map_directory strata_sim_room strata_replay_room
                       strata_tum_room_truth PROPERTIES LABELS portable)
endif()
include(bmi055_tests.cmake)
include(record_tests.cmake)
include(replay_tests.cmake)
include(mapping_tests.cmake)
include(eval_map_tests.cmake)
include(sim_survey_images_tests.cmake)

# strata survey on six real Seneca frames with three broken files among them (where the data is).
set(seneca ${PROJECT_SOURCE_DIR}/../shared/data/seneca)
get_property(estimator_has_survey GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY)
get_property(estimator_has_reconstruction GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY_RECONSTRUCTION)
if(NOT STRATA_TEST_ONLY_LABELS AND estimator_has_survey AND estimator_has_reconstruction AND EXISTS ${seneca}/images)
  find_program(STRATA_GDAL_TRANSLATE gdal_translate)
  add_test(NAME strata_survey_seneca_subset
           COMMAND ${CMAKE_COMMAND} "-DSTRATA=$<TARGET_FILE:strata>" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/survey_work
                   -DDATA=${seneca} -DGDAL_TRANSLATE=${STRATA_GDAL_TRANSLATE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/survey/strata_survey_seneca.cmake)
endif()
# The survey mesh textured per face from the source frames (portable: no image is encoded).
strata_add_test(apps_survey_view_texturer_test SOURCES survey_view_texturer_test.cpp DEPS strata::apps PORTABLE)
# The mine navigation's scan levelling and depth-camera floor height (portable).
strata_add_test(apps_mine_navigation_test SOURCES level_scan_test.cpp depth_floor_height_test.cpp DEPS strata::apps PORTABLE)
# The PMC-SLAM sensor-set comparison on 40 s of the simulated roadway (about 15 s; build machine only).
strata_add_test(apps_mine_experiment_test SOURCES mine_experiment_test.cpp DEPS strata::apps)
if(NOT STRATA_TEST_ONLY_LABELS)
  # strata experiment as a user runs it: 12 s of the roadway (the hover and the take-off), and a bad name.
  add_test(NAME strata_experiment_mine_short
           COMMAND strata experiment mine --duration 12 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_work/experiment)
  set_tests_properties(strata_experiment_mine_short PROPERTIES
                       PASS_REGULAR_EXPRESSION "mine roadway: 12.0 s.*lidar\\+imu\\+depth +[0-9.]+m")
  add_test(NAME strata_experiment_unknown COMMAND strata experiment moon)
  set_tests_properties(strata_experiment_unknown PROPERTIES PASS_REGULAR_EXPRESSION "unknown experiment 'moon' \\(mine\\)")
endif()

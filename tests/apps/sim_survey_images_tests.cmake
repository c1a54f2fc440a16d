# Simulated survey flights as folders of geotagged JPEGs: the plan everywhere, the images where the
# build has OpenCV and exiv2 (the test skips them otherwise); and `strata sim --images` as a user runs it.
strata_add_test(apps_sim_survey_images_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sim_survey_images_test.cpp DEPS strata::apps PORTABLE)
get_property(apps_tests_have_survey_input GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY)
if(NOT STRATA_TEST_ONLY_LABELS AND apps_tests_have_survey_input)
  add_test(NAME strata_sim_field_images
           COMMAND strata sim field --flight survey-120 --images ${CMAKE_CURRENT_BINARY_DIR}/cli_work/survey-120 --frames 2 --seed 5)
  set_tests_properties(strata_sim_field_images PROPERTIES
                       PASS_REGULAR_EXPRESSION "sim images: 2 frames of field survey-120 \\(seed 5\\) into .*GNSS error added RMS")
endif()
if(NOT STRATA_TEST_ONLY_LABELS)
  add_test(NAME strata_sim_images_needs_a_survey_flight
           COMMAND strata sim field --flight hover --images ${CMAKE_CURRENT_BINARY_DIR}/cli_work/hover)
  set_tests_properties(strata_sim_images_needs_a_survey_flight PROPERTIES
                       PASS_REGULAR_EXPRESSION "--images needs a survey flight" LABELS portable)
endif()

# strata eval map (issue 7): a map's DSM and orthophoto accuracy against its simulated world.
strata_add_test(apps_eval_map_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/eval_map_test.cpp DEPS strata::apps PORTABLE)
if(NOT STRATA_TEST_ONLY_LABELS)
  add_test(NAME strata_eval_map_rejects_a_non_map_directory
           COMMAND strata eval map ${CMAKE_CURRENT_LIST_DIR} --world field)
  set_tests_properties(strata_eval_map_rejects_a_non_map_directory PROPERTIES
                       PASS_REGULAR_EXPRESSION "map.txt: cannot open \\(not a map directory\\?\\)" LABELS portable)
endif()

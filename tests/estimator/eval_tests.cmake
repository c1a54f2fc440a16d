# estimator/eval: TUM files, association, Umeyama, ATE, RPE and the relations metric; and the `strata eval` command.
strata_add_test(estimator_eval_test
  SOURCES eval/tum_trajectory_test.cpp eval/association_test.cpp eval/umeyama_test.cpp eval/ate_rpe_test.cpp
          eval/relations_test.cpp
  DEPS strata::estimator PORTABLE)

if(NOT STRATA_TEST_ONLY_LABELS)
  add_test(NAME strata_eval_cli
           COMMAND ${CMAKE_COMMAND} "-DSTRATA=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:strata>"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/eval_cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/eval/strata_eval_cli.cmake)
  set_tests_properties(strata_eval_cli PROPERTIES LABELS portable)
  add_test(NAME strata_eval_relations_cli
           COMMAND ${CMAKE_COMMAND} "-DSTRATA=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:strata>"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/eval_relations_cli_work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/eval/strata_eval_relations_cli.cmake)
  set_tests_properties(strata_eval_relations_cli PROPERTIES LABELS portable)

  # Real data: the two EuRoC V1_01_easy ground truths differ by a median 4.3 cm, max 4.8 cm at their
  # 2,871 common stamps within 3 ms (../shared/data/euroc_v101_micro/README.md, computed there).
  set(euroc_groundtruth ${PROJECT_SOURCE_DIR}/../shared/data/euroc_v101_micro/groundtruth)
  if(EXISTS ${euroc_groundtruth}/V1_01_easy.txt)
    add_test(NAME strata_eval_euroc_groundtruths
             COMMAND strata eval ate --est ${euroc_groundtruth}/V1_01_easy_original.txt
                     --ref ${euroc_groundtruth}/V1_01_easy.txt --align none --max-dt 0.003)
    set_tests_properties(strata_eval_euroc_groundtruths PROPERTIES LABELS portable
      PASS_REGULAR_EXPRESSION "matched 2871 pose pairs.*translation_error.median 0.04(29|30)[0-9]* m.*translation_error.max +0.04[78][0-9]* m")
  endif()

  # Real data: raw wheel odometry against the Freiburg benchmark's relations reproduces the figures of
  # ../shared/data/freiburg2d/README.md (mean +- sample std, robot origin, no relation skipped).
  set(freiburg2d ${PROJECT_SOURCE_DIR}/../shared/data/freiburg2d)
  set(aces_expected "used 1279 relations, skipped 0.*abs_translational_error +0.56[01][0-9]* ± 2.72[56][0-9]* m"
                    ".*sqr_translational_error +7.73[89][0-9]* ± 47.12[23][0-9]* m.*abs_rotational_error +2.21[56][0-9]* "
                    "± 6.17[78][0-9]* deg.*sqr_rotational_error +43.0[34][0-9]* ± 226.6[89][0-9]* deg")
  set(fr079_expected "used 1685 relations, skipped 0.*abs_translational_error +6.54[12][0-9]* ± 13.65[78][0-9]* m"
                     ".*sqr_translational_error +229.2[12][0-9]* ± 646.48[0-9]* m.*abs_rotational_error +30.2[45][0-9]* "
                     "± 45.5[56][0-9]* deg.*sqr_rotational_error +2989.[0-9]* ± 614[34].[0-9]* deg")
  foreach(dataset aces fr079)
    if(EXISTS ${freiburg2d}/${dataset}.relations)
      list(JOIN ${dataset}_expected "" expected)
      add_test(NAME strata_eval_relations_${dataset}_odometry
               COMMAND ${CMAKE_COMMAND} "-DSTRATA=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:strata>"
                       -DWORK=${CMAKE_CURRENT_BINARY_DIR}/eval_relations_${dataset}
                       -DODOMETRY=${freiburg2d}/${dataset}.odom.txt -DRELATIONS=${freiburg2d}/${dataset}.relations
                       "-DEXPECT=${expected}" -P ${CMAKE_CURRENT_SOURCE_DIR}/eval/strata_eval_relations_freiburg.cmake)
      set_tests_properties(strata_eval_relations_${dataset}_odometry PROPERTIES LABELS portable)
    endif()
  endforeach()
endif()

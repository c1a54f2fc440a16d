# estimator/stereo: the EuRoC reader, the camera model, stereo matching and temporal tracking on
# synthetic observations (no OpenCV needed, so also under qemu); the image front end and `strata vio`
# where the build has OpenCV; real EuRoC V1_01 data where ../shared/data/euroc_v101_micro exists.
strata_add_test(estimator_stereo_test
  SOURCES stereo/camera_model_test.cpp stereo/euroc_dataset_test.cpp stereo/matching_test.cpp
  DEPS strata::estimator PORTABLE INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/stereo)

set(euroc_v101_micro ${PROJECT_SOURCE_DIR}/../shared/data/euroc_v101_micro)
set(euroc_definitions "")
if(EXISTS ${euroc_v101_micro}/mav0/imu0/data.csv)
  set(euroc_definitions STRATA_EUROC_V101_MICRO="${euroc_v101_micro}")
  strata_add_test(estimator_stereo_euroc_test SOURCES stereo/euroc_static_init_test.cpp
    DEPS strata::estimator PORTABLE DEFINITIONS ${euroc_definitions})
endif()

get_property(estimator_has_opencv GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_OPENCV)
if(estimator_has_opencv)
  strata_add_test(estimator_stereo_frontend_test SOURCES stereo/frontend_test.cpp
    DEPS strata::estimator INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/stereo DEFINITIONS ${euroc_definitions})
  # The benchmark decodes its PNGs itself; OpenCV's imported targets are local to the estimator's directory.
  find_package(OpenCV 4 QUIET COMPONENTS core imgcodecs)
  strata_add_benchmark(bench_stereo SOURCES stereo/bench_stereo.cpp DEPS strata::estimator opencv_core opencv_imgcodecs)
  if(TARGET bench_stereo)
    target_compile_definitions(bench_stereo PRIVATE STRATA_EUROC_V101_MICRO="${euroc_v101_micro}")
  endif()
  if(NOT STRATA_TEST_ONLY_LABELS AND EXISTS ${euroc_v101_micro}/mav0/imu0/data.csv)
    add_test(NAME strata_vio_euroc_cli
             COMMAND ${CMAKE_COMMAND} -DSTRATA=$<TARGET_FILE:strata> -DDATA=${euroc_v101_micro}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/vio_cli_work -P ${CMAKE_CURRENT_SOURCE_DIR}/stereo/strata_vio_cli.cmake)
    # 95 SIFT pairs take about 75 s of CPU in an unoptimised build; more on a loaded machine.
    set_tests_properties(strata_vio_euroc_cli PROPERTIES TIMEOUT 900)
  endif()
endif()

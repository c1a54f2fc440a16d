# estimator/survey: densification on rendered synthetic ground and the georeference (no OpenCV needed,
# so also under qemu).
strata_add_test(estimator_survey_test
  SOURCES survey/densification_test.cpp survey/georeference_test.cpp
  DEPS strata::estimator PORTABLE INCLUDES ${CMAKE_CURRENT_SOURCE_DIR})

# estimator/survey: the capture-time and JPEG-structure parsers everywhere (also under qemu); the
# folder reader on JPEGs written here where the build has exiv2 and OpenCV; and the real Seneca
# survey (../shared/data/seneca) against its image_index.csv where that folder exists.
strata_add_test(estimator_survey_parsers_test
  SOURCES survey/capture_time_test.cpp survey/jpeg_structure_test.cpp
  DEPS strata::estimator PORTABLE)

get_property(estimator_has_survey GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY)
if(estimator_has_survey)
  # The tests write their JPEGs with OpenCV and tag them with exiv2 (PkgConfig::EXIV2 is global).
  find_package(OpenCV 4 QUIET COMPONENTS core imgcodecs)
  strata_add_test(estimator_survey_input_test SOURCES survey/image_folder_test.cpp
    DEPS strata::estimator PkgConfig::EXIV2 opencv_core opencv_imgcodecs INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/survey)
  set(seneca ${PROJECT_SOURCE_DIR}/../shared/data/seneca)
  if(EXISTS ${seneca}/image_index.csv)
    strata_add_test(estimator_survey_seneca_test SOURCES survey/seneca_input_test.cpp
      DEPS strata::estimator PkgConfig::EXIV2 INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/survey
      DEFINITIONS STRATA_SENECA="${seneca}")
  endif()
endif()

# The pose stage on rendered ground (OpenCV and Ceres).
get_property(estimator_has_reconstruction GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY_RECONSTRUCTION)
if(estimator_has_reconstruction)
  strata_add_test(estimator_survey_reconstruction_test
    SOURCES survey/reconstruction_test.cpp
    DEPS strata::estimator INCLUDES ${CMAKE_CURRENT_SOURCE_DIR})
endif()
if(estimator_has_survey AND estimator_has_reconstruction AND EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/seneca/images)
  strata_add_benchmark(bench_survey SOURCES survey/bench_survey.cpp DEPS strata::estimator)
  if(TARGET bench_survey)
    target_compile_definitions(bench_survey PRIVATE STRATA_SENECA="${PROJECT_SOURCE_DIR}/../shared/data/seneca")
  endif()
endif()

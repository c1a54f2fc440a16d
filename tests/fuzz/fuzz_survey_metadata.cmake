# The survey input's tag reader exists only where the build has exiv2 and OpenCV.
get_property(estimator_has_survey GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY)
if(estimator_has_survey)
  strata_add_fuzz_target(fuzz_survey_metadata SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_survey_metadata.cpp DEPS strata::estimator)
endif()

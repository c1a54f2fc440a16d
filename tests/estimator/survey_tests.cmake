# estimator/survey: densification on rendered synthetic ground (no OpenCV needed, so also under qemu).
strata_add_test(estimator_survey_test
  SOURCES survey/densification_test.cpp
  DEPS strata::estimator PORTABLE INCLUDES ${CMAKE_CURRENT_SOURCE_DIR})

list(APPEND STRATA_ESTIMATOR_SOURCES src/survey/densification.cpp)

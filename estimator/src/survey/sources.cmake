# estimator/survey: the aerial survey's pose stage (docs/survey.md). The georeference is pure Eigen;
# the reconstruction needs OpenCV (features, RANSAC, PnP) and Ceres (bundle adjustment), both
# optional: without them create_reconstruction() says the build lacks them.
list(APPEND STRATA_ESTIMATOR_SOURCES
  src/survey/georeference.cpp
  src/survey/survey_names.cpp)
find_package(Ceres 2 QUIET)
if(OpenCV_FOUND AND Ceres_FOUND)
  list(APPEND STRATA_ESTIMATOR_SOURCES
    src/survey/bundle_adjustment.cpp
    src/survey/incremental_reconstruction.cpp
    src/survey/survey_features.cpp
    src/survey/triangulation.cpp)
  list(APPEND STRATA_ESTIMATOR_PRIVATE_DEPS Ceres::ceres)
  set_property(GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY_RECONSTRUCTION TRUE)
else()
  list(APPEND STRATA_ESTIMATOR_SOURCES src/survey/without_reconstruction.cpp)
endif()
message(STATUS "estimator survey reconstruction: OpenCV ${OpenCV_FOUND}, Ceres ${Ceres_FOUND} ${Ceres_VERSION}")

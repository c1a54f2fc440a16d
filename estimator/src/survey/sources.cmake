# estimator/survey: the aerial survey's input, pose and densification stages (docs/survey.md).
#  - Pure C++/Eigen, built everywhere: the capture-time and JPEG-structure parsers, densification,
#    the georeference.
#  - Input (tags and pixels): exiv2 and OpenCV.
#  - Reconstruction (features, RANSAC, PnP, bundle adjustment): OpenCV and Ceres.
# All three libraries are optional, as OpenCV is for stereo/: the aarch64 cross build has none, and
# there every call says what the build lacks.
list(APPEND STRATA_ESTIMATOR_SOURCES
  src/survey/capture_time.cpp
  src/survey/densification.cpp
  src/survey/frame_problem.cpp
  src/survey/georeference.cpp
  src/survey/jpeg_structure.cpp
  src/survey/survey_names.cpp)
pkg_check_modules(EXIV2 QUIET IMPORTED_TARGET GLOBAL exiv2)
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs features2d calib3d flann)
find_package(Ceres 2 QUIET)
if(EXIV2_FOUND AND OpenCV_FOUND)
  list(APPEND STRATA_ESTIMATOR_SOURCES src/survey/image_folder.cpp src/survey/image_metadata.cpp src/survey/survey_image.cpp)
  list(APPEND STRATA_ESTIMATOR_PRIVATE_DEPS PkgConfig::EXIV2 opencv_core opencv_imgproc opencv_imgcodecs)
  # For tests/estimator and tests/fuzz: the folder reader's tests and fuzz target exist only here.
  set_property(GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY TRUE)
else()
  list(APPEND STRATA_ESTIMATOR_SOURCES src/survey/without_survey_libs.cpp)
endif()
if(OpenCV_FOUND AND Ceres_FOUND)
  list(APPEND STRATA_ESTIMATOR_SOURCES
    src/survey/bundle_adjustment.cpp
    src/survey/incremental_reconstruction.cpp
    src/survey/survey_features.cpp
    src/survey/triangulation.cpp)
  list(APPEND STRATA_ESTIMATOR_PRIVATE_DEPS Ceres::ceres opencv_features2d opencv_calib3d opencv_flann)
  set_property(GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY_RECONSTRUCTION TRUE)
else()
  list(APPEND STRATA_ESTIMATOR_SOURCES src/survey/without_reconstruction.cpp)
endif()
message(STATUS "estimator survey: exiv2 ${EXIV2_FOUND} ${EXIV2_VERSION}, OpenCV ${OpenCV_FOUND}, Ceres ${Ceres_FOUND} ${Ceres_VERSION}")

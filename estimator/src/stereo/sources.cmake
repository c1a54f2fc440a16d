# estimator/stereo: the stereo front end (docs/stereo.md). The EuRoC reader, the camera model, the
# static initialisation, stereo matching and temporal tracking need only Eigen; the image stage
# (rectification, detectors, PNG) needs OpenCV, which is optional as GDAL is for the mapper: the
# aarch64 cross build has none, and there create_stereo_frontend() says the build lacks it.
list(APPEND STRATA_ESTIMATOR_SOURCES
  src/stereo/camera_model.cpp
  src/stereo/euroc_dataset.cpp
  src/stereo/feature_kind.cpp
  src/stereo/feature_set.cpp
  src/stereo/static_initialisation.cpp
  src/stereo/stereo_matching.cpp
  src/stereo/temporal_tracking.cpp)
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs features2d calib3d)
if(OpenCV_FOUND)
  list(APPEND STRATA_ESTIMATOR_SOURCES src/stereo/rectification.cpp src/stereo/stereo_frontend.cpp)
  list(APPEND STRATA_ESTIMATOR_PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d)
  # For tests/estimator: the image front end's tests are added only where it exists.
  set_property(GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_OPENCV TRUE)
else()
  list(APPEND STRATA_ESTIMATOR_SOURCES src/stereo/without_opencv.cpp)
endif()
message(STATUS "estimator stereo front end: OpenCV ${OpenCV_FOUND} ${OpenCV_VERSION}")

# estimator/survey: the aerial-survey pipeline's input stage (docs/survey.md). The capture-time and
# JPEG-structure parsers need nothing; reading the tags needs exiv2 and decoding the pixels OpenCV.
# Both are optional as OpenCV is for stereo/: the aarch64 cross build has neither, and there every
# call says the build has no survey pipeline.
list(APPEND STRATA_ESTIMATOR_SOURCES
  src/survey/capture_time.cpp
  src/survey/frame_problem.cpp
  src/survey/jpeg_structure.cpp)
pkg_check_modules(EXIV2 QUIET IMPORTED_TARGET GLOBAL exiv2)
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs)
if(EXIV2_FOUND AND OpenCV_FOUND)
  list(APPEND STRATA_ESTIMATOR_SOURCES src/survey/image_folder.cpp src/survey/image_metadata.cpp src/survey/survey_image.cpp)
  list(APPEND STRATA_ESTIMATOR_PRIVATE_DEPS PkgConfig::EXIV2 opencv_core opencv_imgproc opencv_imgcodecs)
  # For tests/estimator and tests/fuzz: the folder reader's tests and fuzz target exist only here.
  set_property(GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY TRUE)
else()
  list(APPEND STRATA_ESTIMATOR_SOURCES src/survey/without_survey_libs.cpp)
endif()
message(STATUS "estimator survey input: exiv2 ${EXIV2_FOUND} ${EXIV2_VERSION}, OpenCV ${OpenCV_FOUND}")

# estimator: strapdown INS, EKF / EIF / SEIF in fixed memory, measurement models, georeferencing,
# trajectory evaluation and the MAVLink output to a flight controller. Depends on core only: the apps
# adapt driver samples into the estimator's input types, which is the one logged boundary replay uses.
# Each part lists its sources in src/<part>/sources.cmake, appending to STRATA_ESTIMATOR_SOURCES.
# OpenCV is optional and private: only stereo/'s image stage uses it (src/stereo/sources.cmake).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(STRATA_ESTIMATOR_SOURCES "")
set(STRATA_ESTIMATOR_PRIVATE_DEPS "")
foreach(part math ins filters fusion geo eval mavlink mapfusion slam2d stereo survey)
  include(src/${part}/sources.cmake)
endforeach()

strata_add_module(estimator
  SOURCES ${STRATA_ESTIMATOR_SOURCES}
  DEPS strata::core Eigen3::Eigen
  PRIVATE_DEPS ${STRATA_ESTIMATOR_PRIVATE_DEPS})
# Eigen's asserts stay on in debug builds; the real-time path must not allocate, which the tests check.
# The filters keep their matrices inline at the maximum size (no heap after init), so one filter can be
# megabytes: it is created once at start-up on the heap, never on a stack. Eigen's 128 KiB guard against
# large stack objects would refuse such members, so it is raised to 8 MiB.
target_compile_definitions(strata_estimator PUBLIC EIGEN_MPL2_ONLY EIGEN_STACK_ALLOCATION_LIMIT=8388608)

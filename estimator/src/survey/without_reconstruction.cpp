// The survey reconstruction in a build without OpenCV or Ceres (the aarch64 cross build).
#include "strata/estimator/survey/incremental_reconstruction.hpp"

namespace strata::estimator::survey {

bool survey_reconstruction_available() { return false; }

core::InitResult<std::unique_ptr<IncrementalReconstruction>> create_reconstruction(const ReconstructionConfig&) {
  return core::InitError{core::ErrorCode::unsupported,
                         "this build has no survey reconstruction: it needs OpenCV and Ceres (tools/install-deps.sh)"};
}

}  // namespace strata::estimator::survey

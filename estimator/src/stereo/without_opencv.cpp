// The build without OpenCV (the aarch64 cross build): the EuRoC reader, the static initialisation,
// matching and tracking are there, the image front end is not.
#include "strata/estimator/stereo/stereo_frontend.hpp"

namespace strata::estimator::stereo {

bool stereo_frontend_available() { return false; }

core::InitResult<std::unique_ptr<StereoFrontend>> create_stereo_frontend(const StereoRig&, const StereoFrontendConfig&) {
  return core::InitError{core::ErrorCode::unsupported, "stereo front end: this build has no OpenCV (built without OpenCV)"};
}

}  // namespace strata::estimator::stereo

#pragma once
// Rectification of a calibrated pair with OpenCV's stereoRectify (Bouguet's method: each camera turned
// half the relative rotation, then both about the baseline so that epipolar lines become image rows),
// with zero disparity at infinity. Only in builds with OpenCV (stereo_frontend_available()).
#include "strata/core/status.hpp"
#include "strata/estimator/stereo/camera_model.hpp"

namespace strata::estimator::stereo {

// Errors: a rig whose cameras do not overlap as a horizontal pair (the baseline must be along +x of
// the rectified left camera, the right camera to its right).
core::InitResult<RectifiedStereo> rectify_stereo(const StereoRig& rig);

}  // namespace strata::estimator::stereo

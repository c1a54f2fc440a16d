#pragma once
// The EuRoC / Kalibr camera model: pinhole with radial-tangential ("plumb bob", OpenCV's k1 k2 p1 p2)
// distortion. Pure Eigen, so that the reprojection check and the synthetic tests share one model.
#include <Eigen/Core>

#include "strata/estimator/filters/measurement_models.hpp"

namespace strata::estimator::stereo {

struct PinholeRadtan {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0;
};

// A point in the camera frame (z forward) to raw (distorted) pixels. Requires z > 0.
Eigen::Vector2d project_distorted(const PinholeRadtan& camera, const Vec3& p_camera_m);

// Raw pixels to the undistorted normalised image plane (x/z, y/z), by fixed-point iteration (the
// distortion of these lenses is mild enough for it to converge in a few steps inside the image).
Eigen::Vector2d undistort_normalised(const PinholeRadtan& camera, const Eigen::Vector2d& raw_px);

// A calibrated stereo pair: each camera's model and its pose in the body (IMU) frame, p_B = T_body_cam p_C.
struct StereoRig {
  PinholeRadtan cam0, cam1;  // cam0 is the left camera
  RigidTransform T_body_cam0, T_body_cam1;
};

// The pair after rectification: the rectified left camera is the stereo observation model's camera
// (u, v, disparity). R_rect0_cam0 rotates cam0 vectors into the rectified left frame, R_rect1_cam1 cam1
// vectors into the rectified right frame, which is the left one shifted by baseline_m along x.
struct RectifiedStereo {
  StereoCamera camera;
  Mat3 R_rect0_cam0 = Mat3::Identity();
  Mat3 R_rect1_cam1 = Mat3::Identity();
  RigidTransform T_body_rect0;  // the rectified left camera in the body frame
};

// A point in the rectified left frame as (u, v, disparity) and back (the stereo observation model).
Eigen::Vector3d rectified_uvd(const StereoCamera& camera, const Vec3& p_rect0_m);
Vec3 rectified_point(const StereoCamera& camera, const Eigen::Vector3d& uvd_px);

}  // namespace strata::estimator::stereo

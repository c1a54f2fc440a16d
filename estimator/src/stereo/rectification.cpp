#include "strata/estimator/stereo/rectification.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace strata::estimator::stereo {

namespace {

cv::Mat camera_matrix(const PinholeRadtan& c) {
  return (cv::Mat_<double>(3, 3) << c.fx_px, 0.0, c.cx_px, 0.0, c.fy_px, c.cy_px, 0.0, 0.0, 1.0);
}

cv::Mat distortion(const PinholeRadtan& c) { return (cv::Mat_<double>(1, 4) << c.k1, c.k2, c.p1, c.p2); }

}  // namespace

core::InitResult<RectifiedStereo> rectify_stereo(const StereoRig& rig) {
  // OpenCV wants the right camera's pose as p_cam1 = R p_cam0 + T.
  const Quat q_cam1_cam0 = rig.T_body_cam1.q.conjugate() * rig.T_body_cam0.q;
  const Vec3 t_cam1_cam0 = rig.T_body_cam1.q.conjugate() * (rig.T_body_cam0.t_m - rig.T_body_cam1.t_m);
  cv::Mat R, T, R1, R2, P1, P2, Q;
  const Mat3 R_eigen = q_cam1_cam0.toRotationMatrix();
  cv::eigen2cv(R_eigen, R);
  cv::eigen2cv(t_cam1_cam0, T);
  cv::stereoRectify(camera_matrix(rig.cam0), distortion(rig.cam0), camera_matrix(rig.cam1), distortion(rig.cam1),
                    cv::Size(rig.cam0.width_px, rig.cam0.height_px), R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY,
                    0.0);
  RectifiedStereo out;
  out.camera.fx_px = P1.at<double>(0, 0);
  out.camera.fy_px = P1.at<double>(1, 1);
  out.camera.cx_px = P1.at<double>(0, 2);
  out.camera.cy_px = P1.at<double>(1, 2);
  // P2 = K [I | (-baseline, 0, 0)]: its (0, 3) is -fx * baseline for a right camera on the +x side.
  out.camera.baseline_m = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  if (!(out.camera.baseline_m > 0.0) || std::abs(P2.at<double>(1, 3)) > 1e-9 * std::abs(P2.at<double>(0, 3))) {
    return core::InitError{core::ErrorCode::invalid_argument,
                           "stereo rectification: cam1 is not to the right of cam0 (not a horizontal pair)"};
  }
  cv::cv2eigen(R1, out.R_rect0_cam0);
  cv::cv2eigen(R2, out.R_rect1_cam1);
  out.T_body_rect0.q = (rig.T_body_cam0.q * Quat(Mat3(out.R_rect0_cam0.transpose()))).normalized();
  out.T_body_rect0.t_m = rig.T_body_cam0.t_m;
  return out;
}

}  // namespace strata::estimator::stereo

#pragma once
// A survey frame once placed: its image, the (self-calibrated) camera and its pose in the survey's
// world frame, a local ENU frame in metres (x east, y north, z up) anchored at the survey origin.
// The camera frame is OpenCV's: x right, y down, z along the optical axis. Densification and the
// surface stage read these; the reconstruction writes them.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace strata::estimator::survey {

// An 8-bit image, row-major, `channels` interleaved bytes per pixel (1 grey, 3 RGB), no padding.
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;

  bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
  const std::uint8_t* row(int y) const { return pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width * channels); }
};

// One focal length (square pixels), a principal point and two radial terms: what a consumer camera
// without calibration can be self-calibrated to from a survey (docs/survey.md).
struct SurveyCamera {
  int width_px = 0;
  int height_px = 0;
  double f_px = 0.0;
  double cx_px = 0.0, cy_px = 0.0;
  double k1 = 0.0, k2 = 0.0;

  bool valid() const { return width_px > 0 && height_px > 0 && f_px > 0.0; }

  // A camera-frame point to pixels; false behind the camera.
  bool project(const Eigen::Vector3d& p_camera, Eigen::Vector2d& px) const {
    if (!(p_camera.z() > 1e-9)) return false;
    const double x = p_camera.x() / p_camera.z(), y = p_camera.y() / p_camera.z();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * k2);
    px = Eigen::Vector2d(f_px * radial * x + cx_px, f_px * radial * y + cy_px);
    return true;
  }

  // Pixels to the undistorted normalised plane (x/z, y/z), by fixed-point iteration on the radial
  // factor (converges for the mild distortion of survey lenses inside the image).
  Eigen::Vector2d undistort(const Eigen::Vector2d& px) const {
    const Eigen::Vector2d distorted((px.x() - cx_px) / f_px, (px.y() - cy_px) / f_px);
    Eigen::Vector2d xy = distorted;
    for (int i = 0; i < 10; ++i) {
      const double r2 = xy.squaredNorm();
      xy = distorted / (1.0 + r2 * (k1 + r2 * k2));
    }
    return xy;
  }
};

// A tie point of a view: where it was measured in the image, and where the bundle adjustment put it.
struct TiePoint {
  Eigen::Vector2d px_reference = Eigen::Vector2d::Zero();
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
};

struct PosedView {
  const Image8* grey = nullptr;   // the image the features came from (one channel)
  const Image8* colour = nullptr; // RGB, same size, for texture and orthophoto; may be null
  SurveyCamera camera;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};

}  // namespace strata::estimator::survey

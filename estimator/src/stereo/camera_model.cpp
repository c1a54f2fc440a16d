#include "strata/estimator/stereo/camera_model.hpp"

namespace strata::estimator::stereo {

namespace {

// The radial-tangential distortion of a normalised point (x, y).
Eigen::Vector2d distort(const PinholeRadtan& c, const Eigen::Vector2d& n) {
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + c.k1 * r2 + c.k2 * r2 * r2;
  return {x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x),
          y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y};
}

}  // namespace

Eigen::Vector2d project_distorted(const PinholeRadtan& c, const Vec3& p) {
  const Eigen::Vector2d d = distort(c, Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return {c.fx_px * d.x() + c.cx_px, c.fy_px * d.y() + c.cy_px};
}

Eigen::Vector2d undistort_normalised(const PinholeRadtan& c, const Eigen::Vector2d& raw_px) {
  const Eigen::Vector2d distorted((raw_px.x() - c.cx_px) / c.fx_px, (raw_px.y() - c.cy_px) / c.fy_px);
  // OpenCV's scheme: n = (distorted - tangential(n)) / radial(n), iterated from n = distorted; it
  // converges inside the image for these lenses (checked against project_distorted in the tests).
  Eigen::Vector2d n = distorted;
  for (int i = 0; i < 20; ++i) {
    const double x = n.x(), y = n.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + c.k1 * r2 + c.k2 * r2 * r2;
    const Eigen::Vector2d tangential(2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x),
                                     c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y);
    const Eigen::Vector2d next = (distorted - tangential) / radial;
    const bool converged = (next - n).squaredNorm() < 1e-24;
    n = next;
    if (converged) break;
  }
  return n;
}

Eigen::Vector3d rectified_uvd(const StereoCamera& c, const Vec3& p) {
  return {c.fx_px * p.x() / p.z() + c.cx_px, c.fy_px * p.y() / p.z() + c.cy_px, c.fx_px * c.baseline_m / p.z()};
}

Vec3 rectified_point(const StereoCamera& c, const Eigen::Vector3d& uvd) {
  const double z = c.fx_px * c.baseline_m / uvd.z();
  return {(uvd.x() - c.cx_px) * z / c.fx_px, (uvd.y() - c.cy_px) * z / c.fy_px, z};
}

}  // namespace strata::estimator::stereo

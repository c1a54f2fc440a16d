#pragma once
// A rigid motion in the plane. `T_a_b` maps coordinates in frame b into frame a, so
// T_world_scan = T_world_submap * T_submap_scan, and between(T_world_a, T_world_b) = T_a_b.
#include <Eigen/Core>

#include <cmath>

namespace strata::estimator::slam2d {

// Wraps an angle into (-pi, pi].
inline double wrap_angle_rad(double angle_rad) {
  constexpr double kPi = 3.14159265358979323846;
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

struct Pose2d {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  Eigen::Vector2d translation() const { return {x_m, y_m}; }

  // This pose applied to a point given in its child frame.
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const {
    const double c = std::cos(yaw_rad);
    const double s = std::sin(yaw_rad);
    return {x_m + c * point.x() - s * point.y(), y_m + s * point.x() + c * point.y()};
  }

  // T_a_c = T_a_b * T_b_c.
  Pose2d operator*(const Pose2d& b_c) const {
    const Eigen::Vector2d t = *this * b_c.translation();
    return {t.x(), t.y(), wrap_angle_rad(yaw_rad + b_c.yaw_rad)};
  }

  Pose2d inverse() const {
    const double c = std::cos(yaw_rad);
    const double s = std::sin(yaw_rad);
    return {-(c * x_m + s * y_m), s * x_m - c * y_m, wrap_angle_rad(-yaw_rad)};
  }
};

// T_a_b from T_w_a and T_w_b.
inline Pose2d between(const Pose2d& T_w_a, const Pose2d& T_w_b) { return T_w_a.inverse() * T_w_b; }

}  // namespace strata::estimator::slam2d

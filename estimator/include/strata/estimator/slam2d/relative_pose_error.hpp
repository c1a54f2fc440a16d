#pragma once
// The error of one relative-pose measurement between two planar poses, with its Jacobians, as the pose
// graph linearizes it. The translation part is compared in the `from` frame and the angle separately:
//   e = ( R(yaw_from)^T (t_to - t_from) - t_from_to,  wrap(yaw_to - yaw_from - yaw_from_to) ).
// This is zero exactly when between(T_world_from, T_world_to) equals the measurement, and its Jacobians
// stay simple (no coupling of the angle error into translation), unlike log(inv(T_meas) * between).
// The Jacobians are with respect to additive steps on (x_m, y_m, yaw_rad), the graph's update.
#include "strata/estimator/slam2d/pose2d.hpp"

#include <Eigen/Core>

#include <cmath>

namespace strata::estimator::slam2d {

struct RelativePoseError2d {
  Eigen::Vector3d error;           // (dx_m, dy_m, dyaw_rad)
  Eigen::Matrix3d d_error_d_from;  // d error / d (x, y, yaw) of T_world_from
  Eigen::Matrix3d d_error_d_to;    // d error / d (x, y, yaw) of T_world_to
};

inline RelativePoseError2d relative_pose_error(const Pose2d& T_world_from, const Pose2d& T_world_to,
                                               const Pose2d& T_from_to_measured) {
  const double c = std::cos(T_world_from.yaw_rad);
  const double s = std::sin(T_world_from.yaw_rad);
  const double dx_world_m = T_world_to.x_m - T_world_from.x_m;
  const double dy_world_m = T_world_to.y_m - T_world_from.y_m;
  RelativePoseError2d out;
  out.error << c * dx_world_m + s * dy_world_m - T_from_to_measured.x_m,
      -s * dx_world_m + c * dy_world_m - T_from_to_measured.y_m,
      wrap_angle_rad(T_world_to.yaw_rad - T_world_from.yaw_rad - T_from_to_measured.yaw_rad);
  // R^T is [c s; -s c]; its derivative by yaw_from is [-s c; -c -s].
  out.d_error_d_from << -c, -s, -s * dx_world_m + c * dy_world_m,
      s, -c, -c * dx_world_m - s * dy_world_m,
      0.0, 0.0, -1.0;
  out.d_error_d_to << c, s, 0.0,
      -s, c, 0.0,
      0.0, 0.0, 1.0;
  return out;
}

}  // namespace strata::estimator::slam2d

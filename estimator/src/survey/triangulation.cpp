#include "triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/SVD>

namespace strata::estimator::survey {

bool triangulate_two_view(const CameraPose& a, const Eigen::Vector2d& normalised_a, const CameraPose& b,
                          const Eigen::Vector2d& normalised_b, Eigen::Vector3d& p_world) {
  const auto projection = [](const CameraPose& c) {
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = c.R_camera_world;
    P.col(3) = -c.R_camera_world * c.centre_world;
    return P;
  };
  const Eigen::Matrix<double, 3, 4> Pa = projection(a), Pb = projection(b);
  Eigen::Matrix4d A;
  A.row(0) = normalised_a.x() * Pa.row(2) - Pa.row(0);
  A.row(1) = normalised_a.y() * Pa.row(2) - Pa.row(1);
  A.row(2) = normalised_b.x() * Pb.row(2) - Pb.row(0);
  A.row(3) = normalised_b.y() * Pb.row(2) - Pb.row(1);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X(3)) < 1e-12) return false;
  p_world = X.head<3>() / X(3);
  if (!p_world.allFinite()) return false;
  return (a.R_camera_world * (p_world - a.centre_world)).z() > 0.0 &&
         (b.R_camera_world * (p_world - b.centre_world)).z() > 0.0;
}

double triangulation_angle_deg(const CameraPose& a, const CameraPose& b, const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d ra = (p_world - a.centre_world).normalized();
  const Eigen::Vector3d rb = (p_world - b.centre_world).normalized();
  return std::acos(std::clamp(ra.dot(rb), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

}  // namespace strata::estimator::survey

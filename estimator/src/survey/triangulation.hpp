#pragma once
// Two-view triangulation in normalised coordinates (linear DLT: the null vector of the four
// cross-product rows), with the checks that make a point worth keeping: in front of both cameras and
// seen under an angle wide enough to give depth.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace strata::estimator::survey {

// R_camera_world and the camera centre.
struct CameraPose {
  Eigen::Matrix3d R_camera_world = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();
};

// False when the rays are parallel or the point is behind either camera.
bool triangulate_two_view(const CameraPose& a, const Eigen::Vector2d& normalised_a, const CameraPose& b,
                          const Eigen::Vector2d& normalised_b, Eigen::Vector3d& p_world);

// The angle between the two viewing rays of a point, in degrees.
double triangulation_angle_deg(const CameraPose& a, const CameraPose& b, const Eigen::Vector3d& p_world);

}  // namespace strata::estimator::survey

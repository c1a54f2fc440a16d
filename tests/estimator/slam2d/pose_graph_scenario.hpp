#pragma once
// Pose graphs with a known truth for the pose graph's test and benchmark: laps around a square, poses
// every `step_m`, odometry between consecutive poses with seeded noise, and loop closures from every
// later lap back to the same place on the first lap.
#include "strata/core/random.hpp"
#include "strata/estimator/slam2d/pose_graph.hpp"

#include <cstdint>
#include <vector>

namespace strata::estimator::slam2d::scenario {

struct SquareLapsSpec {
  int laps = 2;
  int poses_per_side = 20;
  double step_m = 0.5;
  // Scan-to-submap matching: 5 mm and 0.03 deg per step.
  double odometry_sigma_m = 0.005;
  double odometry_sigma_rad = 0.0005;
  int loop_closure_every = 10;  // poses; 0 for none
  double loop_sigma_m = 0.02;
  double loop_sigma_rad = 0.005;
  std::uint64_t seed = 7;
};

struct PoseGraphScenario {
  std::vector<Pose2d> truth;
  std::vector<Pose2d> dead_reckoned;  // odometry composed from the first true pose
  std::vector<PoseGraphConstraint2d> constraints;
};

inline Eigen::Matrix3d diagonal_sqrt_information(double sigma_m, double sigma_rad) {
  return Eigen::Vector3d(1.0 / sigma_m, 1.0 / sigma_m, 1.0 / sigma_rad).asDiagonal();
}

inline Pose2d noisy(const Pose2d& T, core::Rng& rng, double sigma_m, double sigma_rad) {
  return T * Pose2d{sigma_m * rng.normal(), sigma_m * rng.normal(), sigma_rad * rng.normal()};
}

inline PoseGraphScenario square_laps(const SquareLapsSpec& spec) {
  constexpr double kHalfPi = 1.57079632679489661923;
  PoseGraphScenario out;
  const int per_lap = 4 * spec.poses_per_side;
  const int count = spec.laps * per_lap + 1;  // back at the start after the last lap
  const double side_m = spec.step_m * spec.poses_per_side;
  const Eigen::Vector2d corners[4] = {{0.0, 0.0}, {side_m, 0.0}, {side_m, side_m}, {0.0, side_m}};
  const Eigen::Vector2d directions[4] = {{1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}};
  for (int i = 0; i < count; ++i) {
    const int in_lap = i % per_lap;
    const int side = in_lap / spec.poses_per_side;
    const Eigen::Vector2d t = corners[side] + directions[side] * (spec.step_m * (in_lap % spec.poses_per_side));
    out.truth.push_back(Pose2d{t.x(), t.y(), wrap_angle_rad(kHalfPi * side)});
  }
  core::Rng rng(spec.seed);
  out.dead_reckoned.push_back(out.truth[0]);
  for (int i = 0; i + 1 < count; ++i) {
    PoseGraphConstraint2d c;
    c.from = i;
    c.to = i + 1;
    c.T_from_to = noisy(between(out.truth[static_cast<std::size_t>(i)], out.truth[static_cast<std::size_t>(i) + 1]),
                        rng, spec.odometry_sigma_m, spec.odometry_sigma_rad);
    c.sqrt_information = diagonal_sqrt_information(spec.odometry_sigma_m, spec.odometry_sigma_rad);
    out.constraints.push_back(c);
    out.dead_reckoned.push_back(out.dead_reckoned.back() * c.T_from_to);
  }
  if (spec.loop_closure_every > 0) {
    for (int i = per_lap; i < count; i += spec.loop_closure_every) {
      PoseGraphConstraint2d c;
      c.from = i % per_lap;  // the same place on the first lap
      c.to = i;
      c.T_from_to = noisy(between(out.truth[static_cast<std::size_t>(c.from)], out.truth[static_cast<std::size_t>(i)]),
                          rng, spec.loop_sigma_m, spec.loop_sigma_rad);
      c.sqrt_information = diagonal_sqrt_information(spec.loop_sigma_m, spec.loop_sigma_rad);
      c.robust = true;
      out.constraints.push_back(c);
    }
  }
  return out;
}

// Loads a scenario with every pose starting where odometry alone puts it.
inline bool load(PoseGraph2d& graph, const PoseGraphScenario& scenario) {
  for (const Pose2d& p : scenario.dead_reckoned) {
    if (graph.add_pose(p) < 0) return false;
  }
  for (const PoseGraphConstraint2d& c : scenario.constraints) {
    if (!graph.add_constraint(c)) return false;
  }
  return true;
}

}  // namespace strata::estimator::slam2d::scenario

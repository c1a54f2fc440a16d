#pragma once
// Fixtures for the scene-mode sensor tests: a vehicle that stays put, and a world that is one plane.
#include <cmath>
#include <optional>

#include "strata/sim/trajectory.hpp"
#include "strata/sim/world/world.hpp"

namespace strata::sim::testing {

// At rest at one pose for ever (exact derivatives: zero).
class StaticTrajectory final : public Trajectory {
 public:
  StaticTrajectory(const Eigen::Vector3d& p_world_m, const Eigen::Quaterniond& q_world_body)
      : p_(p_world_m), q_(q_world_body.normalized()) {}
  TrajectoryPoint at(double t_s) const override {
    TrajectoryPoint p;
    p.t_s = t_s;
    p.p_world_body_m = p_;
    p.q_world_body = q_;
    return p;
  }
  double duration_s() const override { return 1e6; }

 private:
  Eigen::Vector3d p_;
  Eigen::Quaterniond q_;
};

// The half-space n · p >= offset is solid (n unit): a wall or a floor with one albedo. Rendered by
// World's default one-ray-per-pixel loop.
class PlaneWorld final : public world::World {
 public:
  PlaneWorld(const Eigen::Vector3d& n, double offset, double albedo) : n_(n.normalized()), offset_(offset), albedo_(albedo) {}
  std::optional<world::RayHit> raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m) const override {
    if (!inside_free_space(o)) return std::nullopt;
    const double along = n_.dot(d);
    if (along <= 0.0) return std::nullopt;
    const double t = (offset_ - n_.dot(o)) / along;
    if (t > max_range_m) return std::nullopt;
    return world::RayHit{t, -n_, albedo_, world::Material::unknown};
  }
  bool inside_free_space(const Eigen::Vector3d& p) const override { return n_.dot(p) < offset_; }
  std::optional<double> ground_height_m(double, double) const override { return std::nullopt; }

 private:
  Eigen::Vector3d n_;
  double offset_, albedo_;
};

inline Eigen::Quaterniond yaw_pitch_roll(double yaw_rad, double pitch_rad, double roll_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX());
}

}  // namespace strata::sim::testing

#include "strata/sim/world/room_world.hpp"

#include <algorithm>

#include "ray_shapes.hpp"
#include "strata/core/random.hpp"

namespace strata::sim::world {

RoomWorld::RoomWorld(std::uint64_t seed) : texture_(seed) {
  core::Rng rng(seed ^ 0xA5A5A5A5ULL);
  furniture_ = {{
      {Eigen::Vector3d(2.0, 1.0, 0.0), Eigen::Vector3d(3.2, 1.8, 0.75), rng.uniform(0.2, 0.7)},  // table
      {Eigen::Vector3d(5.4, 0.2, 0.0), Eigen::Vector3d(6.0, 1.4, 2.0), rng.uniform(0.2, 0.7)},   // cabinet
      {Eigen::Vector3d(0.3, 3.1, 0.0), Eigen::Vector3d(2.3, 3.9, 0.8), rng.uniform(0.2, 0.7)},   // sofa
  }};
}

bool RoomWorld::inside_free_space(const Eigen::Vector3d& p) const {
  if ((p.array() <= 0.0).any() || (p.array() >= size_m_.array()).any()) return false;
  return std::none_of(furniture_.begin(), furniture_.end(), [&](const RoomBox& b) {
    return (p.array() >= b.min_m.array()).all() && (p.array() <= b.max_m.array()).all();
  });
}

std::optional<double> RoomWorld::ground_height_m(double x_m, double y_m) const {
  if (x_m < 0.0 || y_m < 0.0 || x_m > size_m_.x() || y_m > size_m_.y()) return std::nullopt;
  return 0.0;
}

std::optional<RayHit> RoomWorld::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m) const {
  if (!inside_free_space(o)) return std::nullopt;
  shapes::Entry best;
  if (!shapes::box_exit(o, d, Eigen::Vector3d::Zero(), size_m_, best)) return std::nullopt;
  const RoomBox* hit_box = nullptr;
  for (const RoomBox& b : furniture_) {
    shapes::Entry e;
    if (shapes::box_entry(o, d, b.min_m, b.max_m, best.t, e) && e.t < best.t) {
      best = e;
      hit_box = &b;
    }
  }
  if (best.t > max_range_m) return std::nullopt;
  const Eigen::Vector3d p = o + best.t * d;
  double albedo;
  if (hit_box != nullptr) {
    albedo = hit_box->albedo + 0.05 * texture_.value(p.x() * 4.0 + p.z() * 4.0, p.y() * 4.0 + 300.0);
  } else if (best.normal.z() > 0.5) {  // floor
    albedo = 0.35 + 0.10 * texture_.value(p.x() * 2.0, p.y() * 2.0);
  } else if (best.normal.z() < -0.5) {  // ceiling
    albedo = 0.80 + 0.03 * texture_.value(p.x() + 100.0, p.y() + 100.0);
  } else {
    albedo = 0.60 + 0.10 * texture_.value((p.x() + p.y()) * 3.0 + 200.0, p.z() * 3.0);
  }
  return RayHit{best.t, best.normal, std::clamp(albedo, 0.0, 1.0), Material::unknown};
}

}  // namespace strata::sim::world

// FieldWorld ray casting: objects through the bucket grid, then the height field cell by cell, each
// cell's bilinear patch met exactly (the height along the ray is quadratic in t).
#include <algorithm>
#include <cmath>
#include <limits>

#include "ray_shapes.hpp"
#include "strata/sim/world/field_world.hpp"

namespace strata::sim::world {
namespace {

// Smallest root in [0, length] of a t^2 + b t + c with c > 0 (the ray starts above the patch).
bool first_root(double a, double b, double c, double length, double& root) {
  double best = std::numeric_limits<double>::infinity();
  if (std::abs(a) < 1e-15) {
    if (b >= 0.0) return false;
    best = -c / b;
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return false;
    const double s = std::sqrt(disc);
    const double q = -0.5 * (b + (b >= 0.0 ? s : -s));  // the stable pair of roots: q / a and c / q
    for (const double r : {q / a, q != 0.0 ? c / q : best}) {
      if (r >= 0.0 && r < best) best = r;
    }
  }
  if (!(best <= length)) return false;
  root = best;
  return true;
}

}  // namespace

bool FieldWorld::clip(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double z_lo, double z_hi, double t_max,
                      double& t_begin, double& t_end) const {
  const Eigen::Vector3d lo(0.0, 0.0, z_lo), hi(layout_.size_x_m, layout_.size_y_m, z_hi);
  double t_a = 0.0, t_b = t_max;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    const double t1 = (lo[k] - o[k]) / d[k], t2 = (hi[k] - o[k]) / d[k];
    t_a = std::max(t_a, std::min(t1, t2));
    t_b = std::min(t_b, std::max(t1, t2));
  }
  t_begin = t_a;
  t_end = t_b;
  return t_a <= t_b;
}

bool FieldWorld::terrain_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_begin, double t_end,
                             ObjectHit& hit) const {
  const double g = layout_.grid_m;
  const double ex = d.x() / g, ey = d.y() / g;  // lattice cells per unit t
  bool found = false;
  shapes::walk_grid(o, d, t_begin, t_end, g, nodes_x_ - 1, nodes_y_ - 1, [&](int i, int j, double t_a, double t_b) {
    const std::size_t row = static_cast<std::size_t>(j) * static_cast<std::size_t>(nodes_x_) + static_cast<std::size_t>(i);
    const double h00 = heights_m_[row], h10 = heights_m_[row + 1];
    const double h01 = heights_m_[row + static_cast<std::size_t>(nodes_x_)];
    const double h11 = heights_m_[row + static_cast<std::size_t>(nodes_x_) + 1];
    const double k = h11 - h10 - h01 + h00;
    const double fx0 = (o.x() + t_a * d.x()) / g - i, fy0 = (o.y() + t_a * d.y()) / g - j;
    // Height along the ray from t_a: A + B s + C s^2.
    const double height_a = h00 + (h10 - h00) * fx0 + (h01 - h00) * fy0 + k * fx0 * fy0;
    const double slope = (h10 - h00) * ex + (h01 - h00) * ey + k * (fx0 * ey + fy0 * ex);
    const double curvature = k * ex * ey;
    const double gap_a = o.z() + t_a * d.z() - height_a;
    double s = 0.0;
    if (gap_a > 0.0 && !first_root(-curvature, d.z() - slope, gap_a, t_b - t_a, s)) return false;
    const double fx = fx0 + ex * s, fy = fy0 + ey * s;
    const double dh_dx = ((h10 - h00) + k * fy) / g, dh_dy = ((h01 - h00) + k * fx) / g;
    hit.t = t_a + s;
    hit.normal = Eigen::Vector3d(-dh_dx, -dh_dy, 1.0).normalized();
    const GroundSurface surface = ground_surface(o.x() + hit.t * d.x(), o.y() + hit.t * d.y());
    hit.albedo = surface.albedo;
    hit.material = surface.material;
    found = true;
    return true;
  });
  return found;
}

bool FieldWorld::hit_building(const FieldBuilding& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                              ObjectHit& hit) const {
  shapes::Entry e;
  if (!shapes::convex_entry(o, d, b.planes, t_max, e)) return false;
  const Eigen::Vector3d p = o + e.t * d;
  const bool roof = e.normal.z() > 0.3;
  hit.t = e.t;
  hit.normal = e.normal;
  hit.albedo = std::clamp(roof ? b.roof_albedo + 0.04 * texture_.value(p.x() * 1.5 + 700.0, p.y() * 1.5)
                               : b.wall_albedo + 0.03 * texture_.value(p.x() + p.y() + 900.0, p.z() * 2.0),
                          0.0, 1.0);
  hit.material = roof ? (b.roof_albedo < 0.2 ? Material::roof_tile : Material::roof) : Material::wall;
  return true;
}

bool FieldWorld::hit_tree(const FieldTree& tree, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                          ObjectHit& hit) const {
  shapes::Entry crown, trunk;
  const Eigen::Vector3d centre(tree.centre_m.x(), tree.centre_m.y(), tree.crown_centre_z_m);
  const Eigen::Vector3d radii(tree.crown_radius_m, tree.crown_radius_m, tree.crown_half_height_m);
  const bool crown_hit = shapes::ellipsoid_entry(o, d, centre, radii, t_max, crown);
  const bool trunk_hit = shapes::vertical_cylinder_entry(o, d, tree.centre_m.x(), tree.centre_m.y(), tree.trunk_radius_m,
                                                         tree.ground_z_m - 0.3, tree.crown_centre_z_m,
                                                         crown_hit ? crown.t : t_max, trunk);
  if (trunk_hit) {
    hit = {trunk.t, trunk.normal, 0.2, Material::bark};
    return true;
  }
  if (!crown_hit) return false;
  const Eigen::Vector3d p = o + crown.t * d;
  hit = {crown.t, crown.normal,
         std::clamp(tree.crown_albedo + 0.05 * texture_.value(p.x() * 2.0 + 500.0, p.y() * 2.0 + p.z() * 2.0), 0.0, 1.0),
         Material::foliage};
  return true;
}

bool FieldWorld::object_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_begin, double t_end,
                            ObjectHit& hit) const {
  double best_t = t_end;
  bool found = false;
  shapes::walk_grid(o, d, t_begin, t_end, kBucket_m, buckets_x_, buckets_y_, [&](int i, int j, double, double t_b) {
    const std::size_t bucket = static_cast<std::size_t>(j) * static_cast<std::size_t>(buckets_x_) + static_cast<std::size_t>(i);
    for (std::uint32_t n = bucket_begin_[bucket]; n < bucket_begin_[bucket + 1]; ++n) {
      const std::uint32_t item = bucket_items_[n];
      ObjectHit candidate{};
      const bool got = (item & kTreeFlag) != 0 ? hit_tree(trees_[item & ~kTreeFlag], o, d, best_t, candidate)
                                                : hit_building(buildings_[item], o, d, best_t, candidate);
      if (got && candidate.t < best_t) {
        best_t = candidate.t;
        hit = candidate;
        found = true;
      }
    }
    // An object found here may lie beyond this bucket; stop only once the walk has passed it.
    return found && best_t <= t_b;
  });
  return found;
}

std::optional<RayHit> FieldWorld::raycast(const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& unit_direction_world,
                                          double max_range_m) const {
  if (!inside_free_space(origin_world_m)) return std::nullopt;
  double t_begin = 0.0, t_end = 0.0;
  if (!clip(origin_world_m, unit_direction_world, terrain_min_m_ - 1.0, objects_top_m_, max_range_m, t_begin, t_end)) {
    return std::nullopt;
  }
  ObjectHit hit{};
  const bool object = object_hit(origin_world_m, unit_direction_world, t_begin, t_end, hit);
  ObjectHit ground{};
  // The terrain lies below its highest node: a descending ray need not walk the cells above it.
  double t_ground_begin = t_begin;
  if (unit_direction_world.z() < 0.0) {
    t_ground_begin = std::max(t_begin, (terrain_max_m_ - origin_world_m.z()) / unit_direction_world.z());
  }
  const double t_ground_end = object ? hit.t : t_end;
  if (t_ground_begin <= t_ground_end &&
      terrain_hit(origin_world_m, unit_direction_world, t_ground_begin, t_ground_end, ground) &&
      (!object || ground.t < hit.t)) {
    hit = ground;
  } else if (!object) {
    return std::nullopt;
  }
  return RayHit{hit.t, hit.normal, hit.albedo, hit.material};
}

bool FieldWorld::inside_free_space(const Eigen::Vector3d& p) const {
  if (!(p.x() >= 0.0 && p.x() <= layout_.size_x_m && p.y() >= 0.0 && p.y() <= layout_.size_y_m)) return false;
  if (p.z() <= terrain_height(p.x(), p.y())) return false;
  const int i = std::clamp(static_cast<int>(p.x() / kBucket_m), 0, buckets_x_ - 1);
  const int j = std::clamp(static_cast<int>(p.y() / kBucket_m), 0, buckets_y_ - 1);
  const std::size_t bucket = static_cast<std::size_t>(j) * static_cast<std::size_t>(buckets_x_) + static_cast<std::size_t>(i);
  for (std::uint32_t n = bucket_begin_[bucket]; n < bucket_begin_[bucket + 1]; ++n) {
    const std::uint32_t item = bucket_items_[n];
    if ((item & kTreeFlag) != 0) {
      const FieldTree& t = trees_[item & ~kTreeFlag];
      const double dx = p.x() - t.centre_m.x(), dy = p.y() - t.centre_m.y(), dz = p.z() - t.crown_centre_z_m;
      const double r2 = t.crown_radius_m * t.crown_radius_m, h2 = t.crown_half_height_m * t.crown_half_height_m;
      if ((dx * dx + dy * dy) / r2 + dz * dz / h2 <= 1.0) return false;
      if (dx * dx + dy * dy <= t.trunk_radius_m * t.trunk_radius_m && p.z() <= t.crown_centre_z_m) return false;
    } else {
      const FieldBuilding& b = buildings_[item];
      bool inside = true;
      for (const FieldPlane& plane : b.planes) inside = inside && plane.n.dot(p) <= plane.offset;
      if (inside) return false;
    }
  }
  return true;
}

}  // namespace strata::sim::world

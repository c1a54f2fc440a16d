// FieldWorld construction: terrain, roads and check points, buildings, trees and the bucket index.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "strata/core/random.hpp"
#include "strata/sim/world/field_world.hpp"

namespace strata::sim::world {
namespace {

std::string check_layout(const FieldLayout& l) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!(positive(l.size_x_m) && positive(l.size_y_m) && l.size_x_m >= 100.0 && l.size_y_m >= 100.0 &&
        l.size_x_m <= 5000.0 && l.size_y_m <= 5000.0)) {
    return "size_x_m and size_y_m must be in [100, 5000]";
  }
  if (!(positive(l.grid_m) && l.grid_m <= 10.0)) return "grid_m must be in (0, 10]";
  if (!(l.relief_m >= 0.0 && l.relief_m <= 50.0)) return "relief_m must be in [0, 50]";
  if (!(l.road_width_m >= 3.0 && l.road_width_m <= 20.0)) return "road_width_m must be in [3, 20]";
  if (l.building_count < 0 || l.building_count > 200 || l.tree_count < 0 || l.tree_count > 5000 ||
      l.check_point_count < 0 || l.check_point_count > 300) {
    return "building_count, tree_count or check_point_count out of range";
  }
  return {};
}

// Independent streams of the one seed for each part of the layout, so changing one count keeps the rest.
std::uint64_t stream(std::uint64_t seed, std::uint64_t part) { return seed * 0x9E3779B97F4A7C15ULL + part; }

}  // namespace

core::InitResult<std::unique_ptr<FieldWorld>> FieldWorld::create(const FieldLayout& layout, std::uint64_t seed) {
  if (const std::string problem = check_layout(layout); !problem.empty()) {
    return core::InitError{core::ErrorCode::config_error, "field world: layout: " + problem};
  }
  return std::unique_ptr<FieldWorld>(new FieldWorld(layout, seed));
}

FieldWorld::FieldWorld(const FieldLayout& layout, std::uint64_t seed) : layout_(layout), texture_(stream(seed, 1)) {
  build_terrain(stream(seed, 2));
  place_roads_and_check_points(stream(seed, 3));
  place_buildings(stream(seed, 4));
  place_trees(stream(seed, 5));
  build_buckets();
  index_check_points();
}

void FieldWorld::index_check_points() {
  target_cells_x_ = static_cast<int>(std::ceil(layout_.size_x_m / kTargetCell_m));
  target_cells_y_ = static_cast<int>(std::ceil(layout_.size_y_m / kTargetCell_m));
  target_cells_.assign(static_cast<std::size_t>(target_cells_x_) * static_cast<std::size_t>(target_cells_y_), 0);
  const double half_m = 0.5 * kCheckTargetSide_m;
  for (const CheckPoint& c : check_points_) {
    for (const double dx : {-half_m, half_m}) {
      for (const double dy : {-half_m, half_m}) {
        const int i = std::clamp(static_cast<int>((c.p_world_m.x() + dx) / kTargetCell_m), 0, target_cells_x_ - 1);
        const int j = std::clamp(static_cast<int>((c.p_world_m.y() + dy) / kTargetCell_m), 0, target_cells_y_ - 1);
        target_cells_[static_cast<std::size_t>(j) * static_cast<std::size_t>(target_cells_x_) + static_cast<std::size_t>(i)] = 1;
      }
    }
  }
}

bool FieldWorld::near_check_point(double x_m, double y_m) const {
  const int i = std::clamp(static_cast<int>(x_m / kTargetCell_m), 0, target_cells_x_ - 1);
  const int j = std::clamp(static_cast<int>(y_m / kTargetCell_m), 0, target_cells_y_ - 1);
  return target_cells_[static_cast<std::size_t>(j) * static_cast<std::size_t>(target_cells_x_) + static_cast<std::size_t>(i)] != 0;
}

void FieldWorld::build_terrain(std::uint64_t seed) {
  core::Rng rng(seed);
  const FieldLayout& l = layout_;
  nodes_x_ = static_cast<int>(std::ceil(l.size_x_m / l.grid_m)) + 1;
  nodes_y_ = static_cast<int>(std::ceil(l.size_y_m / l.grid_m)) + 1;
  struct Hill {
    double x, y, sigma, amplitude;
  };
  Hill hills[8];
  for (Hill& h : hills) {
    h = {rng.uniform(0.0, l.size_x_m), rng.uniform(0.0, l.size_y_m), rng.uniform(30.0, 90.0),
         rng.uniform(-0.5, 0.5) * l.relief_m};
  }
  const double slope_x = rng.uniform(-0.004, 0.004), slope_y = rng.uniform(-0.004, 0.004);
  heights_m_.resize(static_cast<std::size_t>(nodes_x_) * static_cast<std::size_t>(nodes_y_));
  terrain_min_m_ = std::numeric_limits<double>::infinity();
  terrain_max_m_ = -terrain_min_m_;
  for (int j = 0; j < nodes_y_; ++j) {
    for (int i = 0; i < nodes_x_; ++i) {
      const double x = i * l.grid_m, y = j * l.grid_m;
      double z = slope_x * x + slope_y * y;
      for (const Hill& h : hills) {
        const double r2 = (x - h.x) * (x - h.x) + (y - h.y) * (y - h.y);
        z += h.amplitude * std::exp(-0.5 * r2 / (h.sigma * h.sigma));
      }
      heights_m_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nodes_x_) + static_cast<std::size_t>(i)] = z;
      terrain_min_m_ = std::min(terrain_min_m_, z);
      terrain_max_m_ = std::max(terrain_max_m_, z);
    }
  }
  objects_top_m_ = terrain_max_m_;
}

bool FieldWorld::near_road(double x_m, double y_m, double margin_m) const {
  const double reach_m = 0.5 * layout_.road_width_m + margin_m;
  if (std::abs(y_m - main_road_y_m_) < reach_m) return true;
  return std::abs(x_m - side_road_x_m_) < reach_m && y_m > main_road_y_m_ - reach_m;
}

void FieldWorld::place_roads_and_check_points(std::uint64_t seed) {
  core::Rng rng(seed);
  const FieldLayout& l = layout_;
  main_road_y_m_ = rng.uniform(0.3, 0.4) * l.size_y_m;
  side_road_x_m_ = rng.uniform(0.45, 0.6) * l.size_x_m;

  parcels_x_ = static_cast<int>(std::ceil(l.size_x_m / kParcel_m));
  const int parcels_y = static_cast<int>(std::ceil(l.size_y_m / kParcel_m));
  parcels_.resize(static_cast<std::size_t>(parcels_x_) * static_cast<std::size_t>(parcels_y));
  for (Parcel& p : parcels_) {
    p = {rng.uniform(0.15, 0.45), rng.uniform(0.04, 0.10), rng.uniform(0.6, 1.2), rng.bernoulli(0.5)};
  }

  // Targets on a jittered grid of three rows, moved off the roads.
  const int columns = (l.check_point_count + 2) / 3;
  const double cell_x = l.size_x_m / std::max(columns, 1), cell_y = l.size_y_m / 3.0;
  const double clear_m = 0.5 * l.road_width_m + 4.0;
  for (int k = 0; k < l.check_point_count; ++k) {
    const int col = k / 3, row = k % 3;
    double x = (col + 0.5 + rng.uniform(-0.25, 0.25)) * cell_x;
    double y = (row + 0.5 + rng.uniform(-0.25, 0.25)) * cell_y;
    if (std::abs(y - main_road_y_m_) < clear_m) y = main_road_y_m_ + (y < main_road_y_m_ ? -clear_m : clear_m);
    if (y > main_road_y_m_ && std::abs(x - side_road_x_m_) < clear_m) {
      x = side_road_x_m_ + (x < side_road_x_m_ ? -clear_m : clear_m);
    }
    check_points_.push_back({k, Eigen::Vector3d(x, y, terrain_height(x, y))});
  }
}

void FieldWorld::place_buildings(std::uint64_t seed) {
  core::Rng rng(seed);
  const FieldLayout& l = layout_;
  for (int attempt = 0; attempt < 2000 && static_cast<int>(buildings_.size()) < l.building_count; ++attempt) {
    FieldBuilding b;
    b.centre_m = Eigen::Vector2d(rng.uniform(20.0, l.size_x_m - 20.0), rng.uniform(20.0, l.size_y_m - 20.0));
    b.yaw_rad = rng.uniform(0.0, std::numbers::pi);
    b.length_m = rng.uniform(8.0, 20.0);
    b.width_m = rng.uniform(6.0, std::min(b.length_m, 12.0));
    const double wall_height_m = rng.uniform(3.0, 7.0);
    const double rise_m = rng.bernoulli(0.7) ? rng.uniform(1.5, 3.0) : 0.0;
    b.wall_albedo = rng.uniform(0.5, 0.8);
    const double roof_shades[3] = {0.18, 0.30, 0.45};  // red tile, grey slate or metal, pale concrete
    b.roof_albedo = roof_shades[rng.below(3)];
    const double radius_m = 0.5 * std::hypot(b.length_m, b.width_m);
    bool clear = !near_road(b.centre_m.x(), b.centre_m.y(), radius_m + 3.0);
    for (const CheckPoint& c : check_points_) {
      clear = clear && (c.p_world_m.head<2>() - b.centre_m).norm() > radius_m + 3.0;
    }
    for (const FieldBuilding& other : buildings_) {
      clear = clear && (other.centre_m - b.centre_m).norm() >
                           radius_m + 0.5 * std::hypot(other.length_m, other.width_m) + 4.0;
    }
    if (!clear) continue;
    const Eigen::Vector2d along(std::cos(b.yaw_rad), std::sin(b.yaw_rad)), across(-along.y(), along.x());
    // Sunk 0.3 m below the lowest corner so no gap shows on a slope.
    double lowest_m = terrain_height(b.centre_m.x(), b.centre_m.y());
    for (const double sa : {-0.5, 0.5}) {
      for (const double sc : {-0.5, 0.5}) {
        const Eigen::Vector2d corner = b.centre_m + sa * b.length_m * along + sc * b.width_m * across;
        lowest_m = std::min(lowest_m, terrain_height(corner.x(), corner.y()));
      }
    }
    b.base_z_m = lowest_m - 0.3;
    b.eave_z_m = lowest_m + wall_height_m;
    b.ridge_z_m = b.eave_z_m + rise_m;
    const Eigen::Vector3d a3(along.x(), along.y(), 0.0), c3(across.x(), across.y(), 0.0);
    const Eigen::Vector3d centre3(b.centre_m.x(), b.centre_m.y(), 0.0);
    b.planes[0] = {a3, a3.dot(centre3) + 0.5 * b.length_m};
    b.planes[1] = {-a3, -a3.dot(centre3) + 0.5 * b.length_m};
    b.planes[2] = {c3, c3.dot(centre3) + 0.5 * b.width_m};
    b.planes[3] = {-c3, -c3.dot(centre3) + 0.5 * b.width_m};
    b.planes[4] = {-Eigen::Vector3d::UnitZ(), -b.base_z_m};
    // Roof halves: z + (rise / half-width) * (+-across . (p - centre)) <= ridge.
    const double pitch = rise_m / (0.5 * b.width_m);
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d raw = Eigen::Vector3d::UnitZ() + (side == 0 ? pitch : -pitch) * c3;
      const double norm = raw.norm();
      b.planes[5 + side] = {raw / norm, (b.ridge_z_m + (side == 0 ? pitch : -pitch) * c3.dot(centre3)) / norm};
    }
    objects_top_m_ = std::max(objects_top_m_, b.ridge_z_m);
    buildings_.push_back(b);
  }
}

void FieldWorld::place_trees(std::uint64_t seed) {
  core::Rng rng(seed);
  const FieldLayout& l = layout_;
  for (int attempt = 0; attempt < 20 * l.tree_count && static_cast<int>(trees_.size()) < l.tree_count; ++attempt) {
    FieldTree t;
    t.centre_m = Eigen::Vector2d(rng.uniform(5.0, l.size_x_m - 5.0), rng.uniform(5.0, l.size_y_m - 5.0));
    t.crown_radius_m = rng.uniform(1.5, 4.0);
    t.crown_half_height_m = rng.uniform(2.0, 4.5);
    const double trunk_height_m = rng.uniform(1.5, 3.5);
    t.trunk_radius_m = rng.uniform(0.12, 0.3);
    t.crown_albedo = rng.uniform(0.08, 0.16);
    bool clear = !near_road(t.centre_m.x(), t.centre_m.y(), t.crown_radius_m + 1.0);
    for (const CheckPoint& c : check_points_) {
      clear = clear && (c.p_world_m.head<2>() - t.centre_m).norm() > t.crown_radius_m + 2.0;
    }
    for (const FieldBuilding& b : buildings_) {
      clear = clear && (b.centre_m - t.centre_m).norm() > 0.5 * std::hypot(b.length_m, b.width_m) + t.crown_radius_m + 1.0;
    }
    if (!clear) continue;
    t.ground_z_m = terrain_height(t.centre_m.x(), t.centre_m.y());
    t.crown_centre_z_m = t.ground_z_m + trunk_height_m + t.crown_half_height_m;
    objects_top_m_ = std::max(objects_top_m_, t.crown_centre_z_m + t.crown_half_height_m);
    trees_.push_back(t);
  }
}

// Each object goes into every bucket its bounding circle's square touches (CSR, built in two passes).
void FieldWorld::build_buckets() {
  buckets_x_ = static_cast<int>(std::ceil(layout_.size_x_m / kBucket_m));
  buckets_y_ = static_cast<int>(std::ceil(layout_.size_y_m / kBucket_m));
  const auto bucket_count = static_cast<std::size_t>(buckets_x_) * static_cast<std::size_t>(buckets_y_);
  std::vector<std::uint32_t> counts(bucket_count, 0);
  const auto for_each_bucket = [&](const Eigen::Vector2d& c, double radius_m, auto&& fn) {
    const int i0 = std::clamp(static_cast<int>(std::floor((c.x() - radius_m) / kBucket_m)), 0, buckets_x_ - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor((c.x() + radius_m) / kBucket_m)), 0, buckets_x_ - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor((c.y() - radius_m) / kBucket_m)), 0, buckets_y_ - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor((c.y() + radius_m) / kBucket_m)), 0, buckets_y_ - 1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) fn(static_cast<std::size_t>(j) * static_cast<std::size_t>(buckets_x_) + static_cast<std::size_t>(i));
    }
  };
  const auto each_object = [&](auto&& fn) {
    for (std::size_t k = 0; k < buildings_.size(); ++k) {
      fn(buildings_[k].centre_m, 0.5 * std::hypot(buildings_[k].length_m, buildings_[k].width_m),
         static_cast<std::uint32_t>(k));
    }
    for (std::size_t k = 0; k < trees_.size(); ++k) {
      fn(trees_[k].centre_m, std::max(trees_[k].crown_radius_m, trees_[k].trunk_radius_m),
         static_cast<std::uint32_t>(k) | kTreeFlag);
    }
  };
  each_object([&](const Eigen::Vector2d& c, double r, std::uint32_t) {
    for_each_bucket(c, r, [&](std::size_t b) { ++counts[b]; });
  });
  bucket_begin_.assign(bucket_count + 1, 0);
  for (std::size_t b = 0; b < bucket_count; ++b) bucket_begin_[b + 1] = bucket_begin_[b] + counts[b];
  bucket_items_.resize(bucket_begin_.back());
  std::vector<std::uint32_t> fill(bucket_begin_.begin(), bucket_begin_.end() - 1);
  each_object([&](const Eigen::Vector2d& c, double r, std::uint32_t item) {
    for_each_bucket(c, r, [&](std::size_t b) { bucket_items_[fill[b]++] = item; });
  });
}

double FieldWorld::terrain_height(double x_m, double y_m) const {
  const double gx = std::clamp(x_m / layout_.grid_m, 0.0, static_cast<double>(nodes_x_ - 1));
  const double gy = std::clamp(y_m / layout_.grid_m, 0.0, static_cast<double>(nodes_y_ - 1));
  const int i = std::min(static_cast<int>(gx), nodes_x_ - 2), j = std::min(static_cast<int>(gy), nodes_y_ - 2);
  const double fx = gx - i, fy = gy - j;
  const std::size_t row = static_cast<std::size_t>(j) * static_cast<std::size_t>(nodes_x_) + static_cast<std::size_t>(i);
  const double h00 = heights_m_[row], h10 = heights_m_[row + 1];
  const double h01 = heights_m_[row + static_cast<std::size_t>(nodes_x_)], h11 = heights_m_[row + static_cast<std::size_t>(nodes_x_) + 1];
  return h00 + (h10 - h00) * fx + (h01 - h00) * fy + (h11 - h10 - h01 + h00) * fx * fy;
}

std::optional<double> FieldWorld::ground_height_m(double x_m, double y_m) const {
  if (!(x_m >= 0.0 && x_m <= layout_.size_x_m && y_m >= 0.0 && y_m <= layout_.size_y_m)) return std::nullopt;
  return terrain_height(x_m, y_m);
}

}  // namespace strata::sim::world

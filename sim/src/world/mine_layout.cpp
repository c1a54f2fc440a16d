// MineWorld construction: checks the geometry and lays the cells out from face A.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "strata/sim/world/mine_world.hpp"

namespace strata::sim::world {
namespace {

// A message naming the bad parameter, or empty.
std::string check_geometry(const MineGeometry& g) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(g.width_m) || !positive(g.height_m)) return "width_m and height_m must be positive";
  if (!positive(g.straight_a_length_m)) return "straight_a_length_m must be positive";
  if (!(positive(g.arc_radius_m) && g.arc_radius_m > g.width_m)) return "arc_radius_m must exceed width_m";
  if (!(positive(g.arc_turn_rad) && g.arc_turn_rad <= std::numbers::pi)) return "arc_turn_rad must be in (0, pi]";
  if (!(positive(g.chamber_side_m) && g.chamber_side_m > g.width_m)) return "chamber_side_m must exceed width_m";
  const double arc_end_m = g.straight_a_length_m + g.arc_radius_m * g.arc_turn_rad;
  const double chamber_begin_m = g.chamber_station_m - 0.5 * g.chamber_side_m;
  const double chamber_end_m = g.chamber_station_m + 0.5 * g.chamber_side_m;
  if (!(chamber_begin_m > arc_end_m + 1.0)) return "the chamber must begin at least 1 m after the arc";
  if (!(std::isfinite(g.length_m) && chamber_end_m + g.width_m < g.length_m)) {
    return "length_m must reach past the chamber";
  }
  if (!(g.wall_relief_m >= 0.0 && g.floor_relief_m >= 0.0 && g.wall_relief_m < 0.1 * g.width_m &&
        g.floor_relief_m < 0.1 * g.height_m)) {
    return "relief amplitudes must be in [0, a tenth of the section)";
  }
  if (!positive(g.relief_cell_m)) return "relief_cell_m must be positive";
  if (!(positive(g.support_spacing_m) && positive(g.support_thickness_m) &&
        g.support_thickness_m < 0.5 * g.support_spacing_m)) {
    return "support_thickness_m must be positive and under half of support_spacing_m";
  }
  if (!(g.support_depth_m >= 0.0 && g.support_depth_m < 0.25 * g.width_m)) {
    return "support_depth_m must be in [0, width_m / 4)";
  }
  return {};
}

}  // namespace

core::InitResult<std::unique_ptr<MineWorld>> MineWorld::create(const MineGeometry& geometry, std::uint64_t seed) {
  if (const std::string problem = check_geometry(geometry); !problem.empty()) {
    return core::InitError{core::ErrorCode::config_error, "mine world: geometry: " + problem};
  }
  return std::unique_ptr<MineWorld>(new MineWorld(geometry, seed));
}

// Relief and texture come from independent streams of the one seed.
MineWorld::MineWorld(const MineGeometry& geometry, std::uint64_t seed)
    : geometry_(geometry),
      relief_lattice_per_m_(1.0 / geometry.relief_cell_m),
      relief_(seed),
      relief_values_(relief_),
      texture_(ValueNoise2d(seed ^ 0x5DEECE66DULL)) {
  build_cells();
  int supports = 1;
  for (const MineCell& cell : cells_) supports = std::max(supports, cell.support_count);
  for (int i = 0; i < supports; ++i) {
    support_shades_.push_back(static_cast<float>(support_shade(static_cast<double>(i))));
  }
}

void MineWorld::build_cells() {
  const MineGeometry& g = geometry_;
  const double half_width_m = 0.5 * g.width_m;
  const auto roadway = [&](double begin_m, double end_m, const Eigen::Vector2d& origin, double yaw_rad) {
    MineCell cell;
    cell.kind = MineCellKind::roadway;
    cell.station_begin_m = begin_m;
    cell.station_end_m = end_m;
    cell.origin_world_m = origin;
    cell.cos_yaw = std::cos(yaw_rad);
    cell.sin_yaw = std::sin(yaw_rad);
    cell.half_width_m = half_width_m;
    cell.opening_begin_half_width_m = half_width_m;
    cell.opening_end_half_width_m = half_width_m;
    // Supports from half a spacing in, none touching a cell end (so a ray never enters a cell inside one).
    cell.first_support_x_m = 0.5 * g.support_spacing_m;
    const double room_m = (end_m - begin_m) - cell.first_support_x_m - g.support_thickness_m;
    cell.support_count = g.support_depth_m > 0.0 && room_m >= 0.0
                             ? static_cast<int>(std::floor(room_m / g.support_spacing_m)) + 1
                             : 0;
    return cell;
  };

  // Straight A from face A along +x.
  MineCell a = roadway(0.0, g.straight_a_length_m, Eigen::Vector2d::Zero(), 0.0);
  a.opening_begin_half_width_m = 0.0;
  cells_.push_back(a);

  // The arc turns left about a centre arc_radius_m to the left of the end of straight A.
  MineCell arc;
  arc.kind = MineCellKind::arc;
  arc.station_begin_m = g.straight_a_length_m;
  arc.station_end_m = g.straight_a_length_m + g.arc_radius_m * g.arc_turn_rad;
  arc.origin_world_m = Eigen::Vector2d(g.straight_a_length_m, g.arc_radius_m);
  arc.cos_yaw = 0.0;  // from the centre towards the arc's start: -y
  arc.sin_yaw = -1.0;
  arc.half_width_m = half_width_m;
  arc.opening_begin_half_width_m = half_width_m;
  arc.opening_end_half_width_m = half_width_m;
  cells_.push_back(arc);

  const double heading_rad = g.arc_turn_rad;
  const Eigen::Vector2d heading(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d arc_end_world =
      arc.origin_world_m + g.arc_radius_m * Eigen::Vector2d(std::sin(heading_rad), -std::cos(heading_rad));
  const double chamber_begin_m = g.chamber_station_m - 0.5 * g.chamber_side_m;
  const double chamber_end_m = g.chamber_station_m + 0.5 * g.chamber_side_m;
  cells_.push_back(roadway(arc.station_end_m, chamber_begin_m, arc_end_world, heading_rad));

  MineCell chamber = roadway(chamber_begin_m, chamber_end_m,
                             arc_end_world + (chamber_begin_m - arc.station_end_m) * heading, heading_rad);
  chamber.kind = MineCellKind::chamber;
  chamber.half_width_m = 0.5 * g.chamber_side_m;
  chamber.support_count = 0;
  cells_.push_back(chamber);

  MineCell b = roadway(chamber_end_m, g.length_m, arc_end_world + (chamber_end_m - arc.station_end_m) * heading,
                       heading_rad);
  b.opening_end_half_width_m = 0.0;
  cells_.push_back(b);
}

Eigen::Vector3d MineWorld::to_local(const MineCell& cell, const Eigen::Vector3d& p_world_m) {
  const double dx = p_world_m.x() - cell.origin_world_m.x(), dy = p_world_m.y() - cell.origin_world_m.y();
  return {cell.cos_yaw * dx + cell.sin_yaw * dy, -cell.sin_yaw * dx + cell.cos_yaw * dy, p_world_m.z()};
}

Eigen::Vector3d MineWorld::direction_to_local(const MineCell& cell, const Eigen::Vector3d& d_world) {
  return {cell.cos_yaw * d_world.x() + cell.sin_yaw * d_world.y(),
          -cell.sin_yaw * d_world.x() + cell.cos_yaw * d_world.y(), d_world.z()};
}

Eigen::Vector3d MineWorld::direction_to_world(const MineCell& cell, const Eigen::Vector3d& d_local) {
  return {cell.cos_yaw * d_local.x() - cell.sin_yaw * d_local.y(),
          cell.sin_yaw * d_local.x() + cell.cos_yaw * d_local.y(), d_local.z()};
}

std::optional<std::size_t> MineWorld::cell_of(const Eigen::Vector3d& p_world_m) const {
  if (p_world_m.z() < 0.0 || p_world_m.z() > geometry_.height_m) return std::nullopt;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const MineCell& cell = cells_[i];
    const Eigen::Vector3d p = to_local(cell, p_world_m);
    if (cell.kind == MineCellKind::arc) {
      const double turn = geometry_.arc_turn_rad;
      const double r = std::hypot(p.x(), p.y());
      if (p.y() >= 0.0 && -std::sin(turn) * p.x() + std::cos(turn) * p.y() <= 0.0 &&
          r >= geometry_.arc_radius_m - cell.half_width_m && r <= geometry_.arc_radius_m + cell.half_width_m) {
        return i;
      }
    } else if (p.x() >= 0.0 && p.x() <= cell.station_end_m - cell.station_begin_m &&
               std::abs(p.y()) <= cell.half_width_m) {
      return i;
    }
  }
  return std::nullopt;
}

bool MineWorld::inside_support(const MineCell& cell, const Eigen::Vector3d& p_local) const {
  if (cell.support_count == 0) return false;
  const MineGeometry& g = geometry_;
  if (std::abs(p_local.y()) < cell.half_width_m - g.support_depth_m && p_local.z() < g.height_m - g.support_depth_m) {
    return false;
  }
  const double k = std::floor((p_local.x() - cell.first_support_x_m) / g.support_spacing_m + 0.5);
  if (k < 0.0 || k >= static_cast<double>(cell.support_count)) return false;
  return std::abs(p_local.x() - (cell.first_support_x_m + k * g.support_spacing_m)) <= 0.5 * g.support_thickness_m;
}

bool MineWorld::inside_free_space(const Eigen::Vector3d& p_world_m) const {
  const std::optional<std::size_t> cell = cell_of(p_world_m);
  return cell && !inside_support(cells_[*cell], to_local(cells_[*cell], p_world_m));
}

std::optional<double> MineWorld::ground_height_m(double x_m, double y_m) const {
  const Eigen::Vector3d probe(x_m, y_m, 0.5 * geometry_.height_m);
  const std::optional<std::size_t> cell = cell_of(probe);
  if (!cell) return std::nullopt;
  TraceHit floor_hit;
  floor_hit.surface = Surface::floor;
  floor_hit.n_out_local = Eigen::Vector3d(0.0, 0.0, -1.0);
  Eigen::Vector3d p_local = to_local(cells_[*cell], probe);
  p_local.z() = 0.0;
  surface_frame(cells_[*cell], p_local, floor_hit);
  // The floor's outward normal is -z, so relief r lowers it to z = -r.
  return -geometry_.floor_relief_m *
         relief_values_.value(floor_hit.a_m * relief_lattice_per_m_, floor_hit.b_m * relief_lattice_per_m_);
}

Eigen::Vector3d MineWorld::centreline_point(double station_m) const {
  const double s = std::clamp(station_m, 0.0, geometry_.length_m);
  for (const MineCell& cell : cells_) {
    if (s > cell.station_end_m && &cell != &cells_.back()) continue;
    const double along_m = s - cell.station_begin_m;
    if (cell.kind == MineCellKind::arc) {
      const double angle = along_m / geometry_.arc_radius_m;
      const Eigen::Vector3d local(geometry_.arc_radius_m * std::cos(angle), geometry_.arc_radius_m * std::sin(angle), 0.0);
      const Eigen::Vector3d w = direction_to_world(cell, local);
      return {cell.origin_world_m.x() + w.x(), cell.origin_world_m.y() + w.y(), 0.0};
    }
    return {cell.origin_world_m.x() + along_m * cell.cos_yaw, cell.origin_world_m.y() + along_m * cell.sin_yaw, 0.0};
  }
  return Eigen::Vector3d::Zero();
}

double MineWorld::centreline_heading_rad(double station_m) const {
  const double arc_begin_m = geometry_.straight_a_length_m;
  const double s = std::clamp(station_m, 0.0, geometry_.length_m);
  if (s <= arc_begin_m) return 0.0;
  return std::min(s - arc_begin_m, geometry_.arc_radius_m * geometry_.arc_turn_rad) / geometry_.arc_radius_m;
}

std::vector<Eigen::Vector3d> MineWorld::centreline_waypoints(double spacing_m) const {
  std::vector<Eigen::Vector3d> points;
  if (!(spacing_m > 0.0)) return points;
  const auto count = static_cast<std::size_t>(std::ceil(geometry_.length_m / spacing_m));
  points.reserve(count + 1);
  for (std::size_t i = 0; i < count; ++i) points.push_back(centreline_point(static_cast<double>(i) * spacing_m));
  points.push_back(centreline_point(geometry_.length_m));
  return points;
}

}  // namespace strata::sim::world

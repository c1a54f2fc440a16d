// FieldWorld ground texture: check targets, roads with markings, crop parcels with rows, grass margins.
#include <algorithm>
#include <cmath>
#include <span>

#include "strata/sim/world/field_world.hpp"

namespace strata::sim::world {
namespace {

constexpr double kMarkingAlbedo = 0.85;
constexpr double kLineHalfWidth_m = 0.075;
constexpr double kDashLength_m = 3.0, kDashPeriod_m = 9.0;
constexpr double kEdgeLineInset_m = 0.3;

// Asphalt with a dashed centre line and solid edge lines; `along` from the road's start, `across` from its
// centre line.
FieldWorld::GroundSurface road_surface(double along_m, double across_m, double half_width_m, bool edge_lines,
                                       double noise) {
  if (std::abs(across_m) < kLineHalfWidth_m && std::fmod(along_m, kDashPeriod_m) < kDashLength_m) {
    return {kMarkingAlbedo, Material::marking};
  }
  if (edge_lines && std::abs(std::abs(across_m) - (half_width_m - kEdgeLineInset_m)) < kLineHalfWidth_m) {
    return {kMarkingAlbedo, Material::marking};
  }
  return {0.10 + 0.5 * noise, Material::asphalt};
}

}  // namespace

FieldWorld::GroundSurface FieldWorld::ground_surface(double x_m, double y_m) const {
  const double half_target_m = 0.5 * kCheckTargetSide_m;
  const std::span<const CheckPoint> targets =
      near_check_point(x_m, y_m) ? std::span<const CheckPoint>(check_points_) : std::span<const CheckPoint>();
  for (const CheckPoint& c : targets) {
    const double dx = x_m - c.p_world_m.x(), dy = y_m - c.p_world_m.y();
    if (std::abs(dx) <= half_target_m && std::abs(dy) <= half_target_m) {
      return (dx >= 0.0) == (dy >= 0.0) ? GroundSurface{0.92, Material::target_white} : GroundSurface{0.05, Material::target_black};
    }
  }
  const double noise = 0.06 * texture_.value(x_m * 0.5, y_m * 0.5) + 0.03 * texture_.value(x_m * 3.0 + 1000.0, y_m * 3.0 + 1000.0);
  const double half_width_m = 0.5 * layout_.road_width_m;
  const double across_main_m = y_m - main_road_y_m_, across_side_m = x_m - side_road_x_m_;
  if (std::abs(across_main_m) < half_width_m) {
    // The north edge line breaks where the side road joins.
    const bool at_junction = across_main_m > 0.0 && std::abs(across_side_m) < half_width_m;
    return road_surface(x_m, across_main_m, half_width_m, !at_junction, noise);
  }
  if (std::abs(across_side_m) < half_width_m && across_main_m > 0.0) {
    return road_surface(across_main_m, across_side_m, half_width_m, true, noise);
  }
  const int parcels_y = static_cast<int>(parcels_.size()) / parcels_x_;
  const int i = std::clamp(static_cast<int>(x_m / kParcel_m), 0, parcels_x_ - 1);
  const int j = std::clamp(static_cast<int>(y_m / kParcel_m), 0, parcels_y - 1);
  const double in_x_m = x_m - i * kParcel_m, in_y_m = y_m - j * kParcel_m;
  constexpr double kMargin_m = 0.75;
  if (in_x_m < kMargin_m || in_x_m > kParcel_m - kMargin_m || in_y_m < kMargin_m || in_y_m > kParcel_m - kMargin_m) {
    return {std::clamp(0.28 + noise, 0.0, 1.0), Material::grass};  // grass margin
  }
  const Parcel& p = parcels_[static_cast<std::size_t>(j) * static_cast<std::size_t>(parcels_x_) + static_cast<std::size_t>(i)];
  const double phase = (p.rows_along_x ? y_m : x_m) / p.row_period_m;
  const double triangle = std::abs(2.0 * (phase - std::floor(phase)) - 1.0);  // crop rows, 0..1
  const Material m = texture_.value(i * 13.1 + 0.5, j * 7.3 + 0.5) > 0.0 ? Material::crop : Material::bare_soil;
  return {std::clamp(p.base_albedo + p.row_contrast * (2.0 * triangle - 1.0) + noise, 0.0, 1.0), m};
}

}  // namespace strata::sim::world

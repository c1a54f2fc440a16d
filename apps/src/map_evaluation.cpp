#include "strata/apps/map_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/estimator/geo/local_geodetic_frame.hpp"

namespace strata::apps {

namespace geo = estimator::geo;
using sim::world::CheckPoint;
using sim::world::FieldWorld;
using sim::world::World;

// ---- Frames -------------------------------------------------------------------------------------

struct MapWorldFrames::Impl {
  geo::LocalGeodeticFrame world, map;
};

namespace {

// A conversion between two valid frames only fails on non-finite input: NaN out, never a crash.
Eigen::Vector3d convert(const geo::LocalGeodeticFrame& from, const geo::LocalGeodeticFrame& to, const Eigen::Vector3d& p) {
  const auto wgs84 = from.enu_to_wgs84(p);
  if (!wgs84.ok()) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const auto out = to.wgs84_to_enu(wgs84.value());
  return out.ok() ? out.value() : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

geo::GeodeticPoint point_of(const mapper::GeodeticAnchor& a) { return {a.latitude_deg, a.longitude_deg, a.height_m}; }

}  // namespace

MapWorldFrames::MapWorldFrames(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MapWorldFrames::MapWorldFrames(MapWorldFrames&&) noexcept = default;
MapWorldFrames& MapWorldFrames::operator=(MapWorldFrames&&) noexcept = default;
MapWorldFrames::~MapWorldFrames() = default;

core::InitResult<MapWorldFrames> MapWorldFrames::create(const std::optional<mapper::GeodeticAnchor>& map_anchor,
                                                        const mapper::GeodeticAnchor& world_origin) {
  if (!map_anchor || (std::fabs(map_anchor->latitude_deg - world_origin.latitude_deg) < 1e-9 &&
                      std::fabs(map_anchor->longitude_deg - world_origin.longitude_deg) < 1e-9 &&
                      std::fabs(map_anchor->height_m - world_origin.height_m) < 1e-3)) {
    return MapWorldFrames(nullptr);
  }
  STRATA_TRY(world, geo::LocalGeodeticFrame::create(point_of(world_origin)));
  STRATA_TRY(map, geo::LocalGeodeticFrame::create(point_of(*map_anchor)));
  return MapWorldFrames(std::make_unique<Impl>(Impl{std::move(world), std::move(map)}));
}

Eigen::Vector3d MapWorldFrames::world_to_map(const Eigen::Vector3d& p) const {
  return impl_ ? convert(impl_->world, impl_->map, p) : p;
}

Eigen::Vector3d MapWorldFrames::map_to_world(const Eigen::Vector3d& p) const {
  return impl_ ? convert(impl_->map, impl_->world, p) : p;
}

// ---- Statistics ---------------------------------------------------------------------------------

ErrorStats error_stats(std::vector<double>& errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  double sum = 0.0, sum2 = 0.0;
  for (double& e : errors) {
    sum += e;
    sum2 += e * e;
    e = std::fabs(e);
  }
  const auto n = static_cast<double>(errors.size());
  s.mean_m = sum / n;
  s.rmse_m = std::sqrt(sum2 / n);
  std::sort(errors.begin(), errors.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * n));
  s.p95_abs_m = errors[std::max<std::size_t>(rank, 1) - 1];
  s.max_abs_m = errors.back();
  return s;
}

namespace {

// ---- DSM truth ----------------------------------------------------------------------------------

constexpr double kSkyAbove_m = 500.0;   // far above any building or tree of the field
constexpr double kRayRange_m = 2000.0;

// The world's top surface under (x, y), world frame. Open sky: a ray straight down from high above.
// Indoors (mine, room): a ray down from just below the ceiling of the free space nearest the measured
// height z_hint_m (searched up and down from it), so a height in the ceiling or inside rock is judged
// against the surface under that ceiling.
std::optional<double> true_surface_z(const World& world, bool open_sky, double x_m, double y_m, double z_hint_m) {
  const Eigen::Vector3d down(0.0, 0.0, -1.0);
  if (open_sky) {
    const std::optional<double> ground = world.ground_height_m(x_m, y_m);
    if (!ground) return std::nullopt;
    const Eigen::Vector3d origin(x_m, y_m, *ground + kSkyAbove_m);
    const auto hit = world.raycast(origin, down, kRayRange_m);
    if (!hit) return std::nullopt;
    return origin.z() - hit->range_m;
  }
  constexpr double kStep_m = 0.05;
  constexpr int kSteps = 200;  // 10 m either way
  std::optional<Eigen::Vector3d> free;
  for (int k = 0; k <= kSteps && !free; ++k) {
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d p(x_m, y_m, z_hint_m + sign * k * kStep_m);
      if (!free && world.inside_free_space(p)) free = p;
    }
  }
  if (!free) return std::nullopt;
  const auto ceiling = world.raycast(*free, Eigen::Vector3d::UnitZ(), 100.0);
  const Eigen::Vector3d origin = *free + (ceiling ? ceiling->range_m - 0.01 : 100.0) * Eigen::Vector3d::UnitZ();
  const auto hit = world.raycast(origin, down, kRayRange_m);
  if (!hit) return std::nullopt;
  return origin.z() - hit->range_m;
}

// ---- Map patches --------------------------------------------------------------------------------

// The cells [i0, i0 + size) x [j0, j0 + size) of the map: ortho grey and DSM height.
struct Patch {
  std::int64_t i0 = 0, j0 = 0;
  int size = 0;
  std::vector<float> grey;     // [0, 1]; NaN: no colour
  std::vector<float> height_m; // NaN: no height
  float grey_at(std::int64_t i, std::int64_t j) const {
    if (i < i0 || j < j0 || i >= i0 + size || j >= j0 + size) return std::numeric_limits<float>::quiet_NaN();
    return grey[static_cast<std::size_t>((j - j0) * size + (i - i0))];
  }
};

// A tile that does not load counts as unmapped (the DSM pass has already reported it as damaged).
Patch read_patch(mapper::TileStore& store, mapper::Tile& tile, std::int64_t i0, std::int64_t j0, int size) {
  Patch p;
  p.i0 = i0;
  p.j0 = j0;
  p.size = size;
  const auto cells = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  p.grey.assign(cells, std::numeric_limits<float>::quiet_NaN());
  p.height_m.assign(cells, std::numeric_limits<float>::quiet_NaN());
  const mapper::TileKey lo = mapper::tile_of({i0, j0}), hi = mapper::tile_of({i0 + size - 1, j0 + size - 1});
  for (std::int32_t ty = lo.iy; ty <= hi.iy; ++ty) {
    for (std::int32_t tx = lo.ix; tx <= hi.ix; ++tx) {
      const mapper::TileKey key{tx, ty};
      if (!store.contains(key) || store.read(key, tile) != mapper::TileLoad::loaded) continue;
      const mapper::CellIndex first = mapper::first_cell(key);
      for (int r = 0; r < size; ++r) {
        const std::int64_t j = j0 + r;
        if (j < first.j || j >= first.j + mapper::kTileEdgeCells) continue;
        for (int c = 0; c < size; ++c) {
          const std::int64_t i = i0 + c;
          if (i < first.i || i >= first.i + mapper::kTileEdgeCells) continue;
          const auto k = static_cast<std::size_t>(mapper::offset_in_tile({i, j}));
          const auto out = static_cast<std::size_t>(r) * static_cast<std::size_t>(size) + static_cast<std::size_t>(c);
          if (tile.ortho.nadir_quality[k] > 0) {
            const int sum = tile.ortho.rgb[3 * k] + tile.ortho.rgb[3 * k + 1] + tile.ortho.rgb[3 * k + 2];
            p.grey[out] = static_cast<float>(sum) / (3.0f * 255.0f);
          }
          if (tile.elevation.count[k] > 0) p.height_m[out] = tile.elevation.height_m[k];
        }
      }
    }
  }
  return p;
}

// ---- Target matching ----------------------------------------------------------------------------

// The ideal target (FieldWorld's albedo: white where x and y from the centre have the same sign, black
// elsewhere, a kCheckTargetSide_m square) integrated over each map cell: a camera's pixel averages
// the ground it sees, so the template is the pattern's cell means, exact for any sub-cell centre.
// Per axis, the mean of sign(t) over [a, b] clipped to the square is (G(b) - G(a)) / res with
// G(t) = |clamp(t, -h, h)|.
struct Match {
  bool valid = false;
  double ncc = 0.0;
  double contrast = 0.0;
};

class TargetMatcher {
 public:
  TargetMatcher(const Patch& patch, double resolution_m)
      : patch_(patch), res_(resolution_m), half_(0.5 * FieldWorld::kCheckTargetSide_m) {}

  // Share of the cells under the target centred at (cx, cy) that have colour.
  double coverage(double cx_m, double cy_m) const {
    int cells = 0, coloured = 0;
    for_cells(cx_m, cy_m, [&](std::int64_t i, std::int64_t j, double) {
      ++cells;
      coloured += std::isnan(patch_.grey_at(i, j)) ? 0 : 1;
    });
    return cells > 0 ? static_cast<double>(coloured) / cells : 0.0;
  }

  // Pearson correlation of the cells' grey with the template centred at (cx, cy), over the cells it
  // covers; invalid when fewer than 90 % of them (by template weight) have colour.
  Match at(double cx_m, double cy_m) const {
    double sw = 0.0, sp = 0.0, sww = 0.0, spp = 0.0, swp = 0.0, n = 0.0, weight_all = 0.0, weight_seen = 0.0;
    double white = 0.0, white_w = 0.0, black = 0.0, black_w = 0.0;
    for_cells(cx_m, cy_m, [&](std::int64_t i, std::int64_t j, double w) {
      weight_all += std::fabs(w);
      const float g = patch_.grey_at(i, j);
      if (std::isnan(g)) return;
      const auto p = static_cast<double>(g);
      weight_seen += std::fabs(w);
      sw += w;
      sp += p;
      sww += w * w;
      spp += p * p;
      swp += w * p;
      n += 1.0;
      (w > 0.0 ? white : black) += std::fabs(w) * p;
      (w > 0.0 ? white_w : black_w) += std::fabs(w);
    });
    Match m;
    if (n < 4.0 || weight_seen < 0.9 * weight_all || white_w <= 0.0 || black_w <= 0.0) return m;
    const double cov = swp - sw * sp / n, var_w = sww - sw * sw / n, var_p = spp - sp * sp / n;
    if (!(var_w > 0.0) || !(var_p > 1e-12)) return m;
    m.valid = true;
    m.ncc = cov / std::sqrt(var_w * var_p);
    m.contrast = white / white_w - black / black_w;
    return m;
  }

 private:
  static double clipped_abs(double t, double h) { return std::fabs(std::clamp(t, -h, h)); }

  // Calls f(i, j, template weight in [-1, 1]) for each cell the target square centred at (cx, cy)
  // overlaps.
  template <typename F>
  void for_cells(double cx_m, double cy_m, F&& f) const {
    const auto i_lo = static_cast<std::int64_t>(std::floor((cx_m - half_) / res_));
    const auto i_hi = static_cast<std::int64_t>(std::floor((cx_m + half_) / res_));
    const auto j_lo = static_cast<std::int64_t>(std::floor((cy_m - half_) / res_));
    const auto j_hi = static_cast<std::int64_t>(std::floor((cy_m + half_) / res_));
    for (std::int64_t j = j_lo; j <= j_hi; ++j) {
      const double y0 = static_cast<double>(j) * res_ - cy_m;
      const double wy = (clipped_abs(y0 + res_, half_) - clipped_abs(y0, half_)) / res_;
      const double ay = (std::min(y0 + res_, half_) - std::max(y0, -half_)) / res_;  // share inside the square
      if (ay <= 1e-9) continue;
      for (std::int64_t i = i_lo; i <= i_hi; ++i) {
        const double x0 = static_cast<double>(i) * res_ - cx_m;
        const double wx = (clipped_abs(x0 + res_, half_) - clipped_abs(x0, half_)) / res_;
        const double ax = (std::min(x0 + res_, half_) - std::max(x0, -half_)) / res_;
        if (ax <= 1e-9) continue;
        f(i, j, wx * wy);
      }
    }
  }

  const Patch& patch_;
  double res_;
  double half_;
};

// The vertex of the parabola through (-1, a), (0, b), (1, c), in [-0.5, 0.5] steps.
double parabola_vertex(double a, double b, double c) {
  const double d = a - 2.0 * b + c;
  if (!(d < 0.0)) return 0.0;
  return std::clamp(0.5 * (a - c) / d, -0.5, 0.5);
}

void find_target(const TargetMatcher& matcher, const MapEvaluationOptions& o, double res, CheckPointResult& r) {
  const double tx = r.truth_m.x(), ty = r.truth_m.y();
  // Coarse: target centres on the cell corners within the search radius.
  const auto steps = static_cast<int>(std::floor(o.search_radius_m / res));
  const double base_x = std::round(tx / res) * res, base_y = std::round(ty / res) * res;
  const int n = 2 * steps + 1;
  std::vector<double> score(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), -2.0);
  int best_u = -1, best_v = -1;
  double best = -2.0;
  for (int v = 0; v < n; ++v) {
    for (int u = 0; u < n; ++u) {
      const Match m = matcher.at(base_x + (u - steps) * res, base_y + (v - steps) * res);
      if (!m.valid) continue;
      score[static_cast<std::size_t>(v * n + u)] = m.ncc;
      if (m.ncc > best) {
        best = m.ncc;
        best_u = u;
        best_v = v;
      }
    }
  }
  if (best_u < 0) {
    r.reason = "no complete target-sized window in the search area";
    return;
  }
  double second = -1.0;
  for (int v = 0; v < n; ++v) {
    for (int u = 0; u < n; ++u) {
      if (std::hypot(u - best_u, v - best_v) * res > o.ambiguity_radius_m) {
        second = std::max(second, score[static_cast<std::size_t>(v * n + u)]);
      }
    }
  }
  // Fine: a grid of res / 20 over +-1 cell around the coarse peak, then a parabola through the finest
  // peak and its neighbours along each axis.
  constexpr int kFine = 20;
  const double cx0 = base_x + (best_u - steps) * res, cy0 = base_y + (best_v - steps) * res;
  const double h = res / kFine;
  const auto fine_at = [&](double a, double b) {
    const Match m = matcher.at(cx0 + a * h, cy0 + b * h);
    return m.valid ? m.ncc : -2.0;
  };
  int fa = 0, fb = 0;
  double fine_best = -2.0;
  for (int b = -kFine; b <= kFine; ++b) {
    for (int a = -kFine; a <= kFine; ++a) {
      const double s = fine_at(a, b);
      if (s > fine_best) {
        fine_best = s;
        fa = a;
        fb = b;
      }
    }
  }
  const double da = parabola_vertex(fine_at(fa - 1, fb), fine_best, fine_at(fa + 1, fb));
  const double db = parabola_vertex(fine_at(fa, fb - 1), fine_best, fine_at(fa, fb + 1));
  r.found_x_m = cx0 + (fa + da) * h;
  r.found_y_m = cy0 + (fb + db) * h;
  const Match m = matcher.at(r.found_x_m, r.found_y_m);
  r.score = m.valid ? m.ncc : fine_best;
  r.contrast = m.contrast;
  r.second_peak = second;
  r.dx_m = r.found_x_m - tx;
  r.dy_m = r.found_y_m - ty;
  char why[160];
  if (r.score < o.min_score) {
    std::snprintf(why, sizeof why, "weak: peak correlation %.2f < %.2f", r.score, o.min_score);
  } else if (r.contrast < o.min_contrast) {
    std::snprintf(why, sizeof why, "weak: contrast %.2f < %.2f", r.contrast, o.min_contrast);
  } else if (second > o.max_second_peak * r.score) {
    std::snprintf(why, sizeof why, "ambiguous: another peak of %.2f (best %.2f) more than %.1f m away", second, r.score,
                  o.ambiguity_radius_m);
  } else if (best_u == 0 || best_v == 0 || best_u == n - 1 || best_v == n - 1) {
    std::snprintf(why, sizeof why, "peak on the edge of the %.1f m search window", o.search_radius_m);
  } else {
    r.found = true;
    return;
  }
  r.reason = why;
}

}  // namespace

core::InitResult<MapEvaluation> evaluate_map(mapper::TileStore& store, const World& world,
                                             std::span<const CheckPoint> check_points, const MapWorldFrames& frames,
                                             const MapEvaluationOptions& options) {
  MapEvaluation out;
  const mapper::GridGeometry grid = store.geometry();
  out.resolution_m = grid.resolution_m;
  out.frames_identity = frames.identity();
  const std::vector<mapper::TileKey> keys = store.list_tiles();
  if (keys.empty()) {
    return core::InitError{core::ErrorCode::not_found,
                           "map " + store.directory().string() + ": no tiles in " + (store.directory() / "tiles").string()};
  }
  auto tile = std::make_unique<mapper::Tile>();

  // DSM, tile by tile.
  std::vector<double> errors, grid_errors;
  // A cell holds a 5 m grid node when a multiple of 5 m lies in [its lower edge, + resolution) on both axes.
  const auto holds_grid_node = [&](std::int64_t index) {
    const double lower_m = static_cast<double>(index) * grid.resolution_m;
    const double first_node_m = std::ceil(lower_m / 5.0 - 1e-9) * 5.0;  // the first multiple of 5 m at or above
    return first_node_m < lower_m + grid.resolution_m - 1e-9;
  };
  for (const mapper::TileKey key : keys) {
    ++out.dsm.tiles;
    if (store.read(key, *tile) != mapper::TileLoad::loaded) {
      ++out.dsm.tiles_damaged;
      continue;
    }
    const mapper::CellIndex first = mapper::first_cell(key);
    for (int k = 0; k < mapper::kTileCellCount; ++k) {
      if (tile->elevation.count[static_cast<std::size_t>(k)] == 0) continue;
      ++out.dsm.cells_with_height;
      const mapper::CellIndex c{first.i + k % mapper::kTileEdgeCells, first.j + k / mapper::kTileEdgeCells};
      const auto h = static_cast<double>(tile->elevation.height_m[static_cast<std::size_t>(k)]);
      const Eigen::Vector3d p_world = frames.map_to_world({grid.cell_centre_x_m(c), grid.cell_centre_y_m(c), h});
      const std::optional<double> z = true_surface_z(world, options.open_sky, p_world.x(), p_world.y(), p_world.z());
      if (!z) {
        ++out.dsm.cells_without_truth;
        continue;
      }
      errors.push_back(h - frames.world_to_map({p_world.x(), p_world.y(), *z}).z());
      if (holds_grid_node(c.i) && holds_grid_node(c.j)) grid_errors.push_back(errors.back());
    }
  }
  if (out.dsm.tiles_damaged == out.dsm.tiles) {
    return core::InitError{core::ErrorCode::corrupt_data,
                           "map " + store.directory().string() + ": none of its " + std::to_string(keys.size()) +
                               " tiles could be read (damaged: renamed to *.damaged)"};
  }
  if (out.dsm.tiles_damaged > 0) {
    const auto& events = store.events();
    for (std::size_t k = 0; k < events.size(); ++k) out.warnings.push_back(store.describe(events[k]));
  }
  out.dsm.error = error_stats(errors);
  out.dsm.error_5m_grid = error_stats(grid_errors);

  // Check points: the DSM cell under each, and the target in the orthophoto around it.
  const int half_cells = static_cast<int>(std::ceil((options.search_radius_m + FieldWorld::kCheckTargetSide_m) / grid.resolution_m)) + 2;
  std::vector<double> dz;
  double sum_x2 = 0.0, sum_y2 = 0.0, sum_x = 0.0, sum_y = 0.0;
  for (const CheckPoint& cp : check_points) {
    CheckPointResult r;
    r.id = cp.id;
    r.truth_m = frames.world_to_map(cp.p_world_m);
    if (!grid.in_range(r.truth_m.x(), r.truth_m.y())) {
      r.reason = "outside the map grid";
      out.points.push_back(std::move(r));
      continue;
    }
    const mapper::CellIndex centre = grid.cell_of(r.truth_m.x(), r.truth_m.y());
    const Patch patch = read_patch(store, *tile, centre.i - half_cells, centre.j - half_cells, 2 * half_cells + 1);
    const float h = patch.height_m[static_cast<std::size_t>(half_cells * patch.size + half_cells)];
    if (!std::isnan(h)) {
      r.dsm_dz_m = static_cast<double>(h) - r.truth_m.z();
      dz.push_back(*r.dsm_dz_m);
    }
    const TargetMatcher matcher(patch, grid.resolution_m);
    r.in_coverage = matcher.coverage(r.truth_m.x(), r.truth_m.y()) >= options.min_coverage;
    if (!r.in_coverage) {
      r.reason = "outside the orthophoto's coverage";
    } else {
      ++out.ortho_in_coverage;
      find_target(matcher, options, grid.resolution_m, r);
      if (r.found) {
        ++out.ortho_found;
        sum_x += r.dx_m;
        sum_y += r.dy_m;
        sum_x2 += r.dx_m * r.dx_m;
        sum_y2 += r.dy_m * r.dy_m;
      }
    }
    out.points.push_back(std::move(r));
  }
  out.check_dz = error_stats(dz);
  if (out.ortho_found > 0) {
    const auto n = static_cast<double>(out.ortho_found);
    out.ortho_mean_dx_m = sum_x / n;
    out.ortho_mean_dy_m = sum_y / n;
    out.ortho_rmse_x_m = std::sqrt(sum_x2 / n);
    out.ortho_rmse_y_m = std::sqrt(sum_y2 / n);
    out.ortho_rmse_m = std::sqrt((sum_x2 + sum_y2) / n);
  }
  return out;
}

}  // namespace strata::apps

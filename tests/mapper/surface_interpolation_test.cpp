// The per-frame DSM by inverse-distance weighting: exact at the samples, true 1/d^p weights (hand
// values for p = 1 and 2), the zero-distance guard, no extrapolation past max_distance_m, bad points
// counted and skipped, no allocation per frame, and the cells landing in the tile map.
#include "strata/mapper/surface_interpolation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mapper_test_support.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/mapper/tile_map.hpp"

namespace strata::mapper {
namespace {

constexpr double kRes = 0.1;

struct Points {
  std::vector<double> x, y, z, v;
  void add(double px, double py, double pz, double pv = 0.01) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    v.push_back(pv);
  }
  SurfacePointsView view() const { return {x, y, z, v}; }
};

// A lattice of points over [x0, x1] x [y0, y1] with a height function.
template <typename F>
Points lattice(double x0, double x1, double y0, double y1, double step, F height) {
  Points p;
  for (double y = y0; y <= y1 + 1e-9; y += step)
    for (double x = x0; x <= x1 + 1e-9; x += step) p.add(x, y, height(x, y));
  return p;
}

TEST(SurfaceInterpolation, ExactAtTheSamplePoints) {
  SurfaceInterpolator idw({}, GridGeometry{kRes});
  // Samples at cell centres 1 m apart, heights all different.
  Points p;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) p.add((10 * i + 0.5) * kRes, (10 * j + 0.5) * kRes, 0.37 * i - 0.21 * j * j);
  idw.interpolate(p.view());
  EXPECT_EQ(idw.counts().points_used, 36u);
  EXPECT_EQ(idw.counts().cells_exact, 36u);
  for (std::size_t k = 0; k < p.x.size(); ++k) {
    const CellIndex c = GridGeometry{kRes}.cell_of(p.x[k], p.y[k]);
    const int column = static_cast<int>(c.i - idw.first_cell().i), row = static_cast<int>(c.j - idw.first_cell().j);
    EXPECT_EQ(idw.height_m(column, row), static_cast<float>(p.z[k])) << k;
    EXPECT_FLOAT_EQ(idw.variance_m2(column, row), 0.01f);
  }
  // Between samples the height is a blend, strictly inside the neighbours' range.
  SurfaceEstimate e;
  ASSERT_TRUE(idw.estimate(0.55, 0.05, e));
  EXPECT_FALSE(e.exact);
  EXPECT_GT(e.z_m, std::min(p.z[0], p.z[1]));
  EXPECT_LT(e.z_m, std::max(p.z[0], p.z[1]));
}

// Three points 1, 2 and 3 m from the query: weights 1, 1/4, 1/9 for p = 2 and 1, 1/2, 1/3 for p = 1.
Points three_points() {
  Points p;
  p.add(1.0, 0.0, 1.0);
  p.add(0.0, 2.0, 4.0);
  p.add(-3.0, 0.0, 10.0);
  return p;
}

SurfaceInterpolationConfig wide(double power) {
  SurfaceInterpolationConfig c;
  c.power = power;
  c.search_radius_m = 5.0;
  c.max_distance_m = 2.0;
  return c;
}

TEST(SurfaceInterpolation, InverseSquareDistanceWeightsByHand) {
  SurfaceInterpolator idw(wide(2.0), GridGeometry{kRes});
  const Points p = three_points();
  idw.interpolate(p.view());
  SurfaceEstimate e;
  ASSERT_TRUE(idw.estimate(0.0, 0.0, e));
  EXPECT_EQ(e.neighbours, 3);
  // (1 + 4/4 + 10/9) / (1 + 1/4 + 1/9) = (28/9) / (49/36) = 16/7.
  EXPECT_NEAR(e.z_m, 16.0 / 7.0, 1e-12);
  // Spread: (81 + 144/4 + 2916/9) / 49 / (49/36) = 324/49, plus the points' 0.01.
  EXPECT_NEAR(e.variance_m2, 324.0 / 49.0 + 0.01, 1e-12);
}

TEST(SurfaceInterpolation, InverseDistanceWeightsByHand) {
  SurfaceInterpolator idw(wide(1.0), GridGeometry{kRes});
  const Points p = three_points();
  idw.interpolate(p.view());
  SurfaceEstimate e;
  ASSERT_TRUE(idw.estimate(0.0, 0.0, e));
  // (1 + 4/2 + 10/3) / (1 + 1/2 + 1/3) = (19/3) / (11/6) = 38/11.
  EXPECT_NEAR(e.z_m, 38.0 / 11.0, 1e-12);
}

TEST(SurfaceInterpolation, KNearestOnlyWithinTheRadius) {
  SurfaceInterpolationConfig c = wide(2.0);
  c.k_nearest = 2;
  SurfaceInterpolator idw(c, GridGeometry{kRes});
  const Points p = three_points();
  idw.interpolate(p.view());
  SurfaceEstimate e;
  ASSERT_TRUE(idw.estimate(0.0, 0.0, e));
  EXPECT_EQ(e.neighbours, 2);
  EXPECT_NEAR(e.z_m, (1.0 + 4.0 / 4.0) / (1.0 + 1.0 / 4.0), 1e-12);
  c.k_nearest = 8;
  c.search_radius_m = 2.5;  // the 3 m point is out
  SurfaceInterpolator near(c, GridGeometry{kRes});
  near.interpolate(p.view());
  ASSERT_TRUE(near.estimate(0.0, 0.0, e));
  EXPECT_EQ(e.neighbours, 2);
}

TEST(SurfaceInterpolation, ZeroDistanceTakesThePointWithinTheCentreTolerance) {
  SurfaceInterpolator idw(wide(2.0), GridGeometry{kRes});
  Points p = three_points();
  p.add(0.0, 0.0, -2.5, 0.04);
  idw.interpolate(p.view());
  SurfaceEstimate e;
  ASSERT_TRUE(idw.estimate(0.0, 0.0, e));
  EXPECT_TRUE(e.exact);
  EXPECT_EQ(e.z_m, -2.5);
  EXPECT_EQ(e.variance_m2, 0.04);
  ASSERT_TRUE(idw.estimate(0.0005, 0.0, e));  // 0.5 mm: inside the 1 mm tolerance
  EXPECT_TRUE(e.exact);
  EXPECT_EQ(e.z_m, -2.5);
  ASSERT_TRUE(idw.estimate(0.005, 0.0, e));   // 5 mm: weighted, finite, dominated by the point
  EXPECT_FALSE(e.exact);
  EXPECT_TRUE(std::isfinite(e.z_m));
  EXPECT_NEAR(e.z_m, -2.5, 1e-3);
}

TEST(SurfaceInterpolation, NoExtrapolationBeyondTheMaxDistance) {
  SurfaceInterpolationConfig c;
  c.max_distance_m = 1.0;
  c.search_radius_m = 3.0;
  SurfaceInterpolator idw(c, GridGeometry{kRes});
  // A 10 x 10 m square of points 0.5 m apart with a 4 x 4 m hole in its middle.
  Points p;
  for (double y = 0.0; y <= 10.0 + 1e-9; y += 0.5)
    for (double x = 0.0; x <= 10.0 + 1e-9; x += 0.5)
      if (!(x > 3.0 && x < 7.0 && y > 3.0 && y < 7.0)) p.add(x, y, 0.1 * x);
  idw.interpolate(p.view());
  SurfaceEstimate e;
  EXPECT_FALSE(idw.estimate(5.0, 5.0, e));   // 1.5 m from the nearest point
  EXPECT_FALSE(idw.estimate(11.5, 5.0, e));  // outside the footprint
  EXPECT_FALSE(idw.estimate(-4.0e12, 3.0e12, e));
  EXPECT_FALSE(idw.estimate(std::numeric_limits<double>::quiet_NaN(), 5.0, e));
  EXPECT_TRUE(idw.estimate(3.9, 5.0, e));    // 0.9 m from the hole's edge
  EXPECT_GT(idw.counts().cells_empty, 0u);
  EXPECT_EQ(idw.counts().cells_interpolated + idw.counts().cells_empty,
            static_cast<std::uint64_t>(idw.columns()) * static_cast<std::uint64_t>(idw.rows()));
  // Every cell with a height has a point within the max distance, and every cell without has none.
  const GridGeometry grid{kRes};
  for (int row = 0; row < idw.rows(); ++row)
    for (int column = 0; column < idw.columns(); ++column) {
      const CellIndex cell{idw.first_cell().i + column, idw.first_cell().j + row};
      const double cx = grid.cell_centre_x_m(cell), cy = grid.cell_centre_y_m(cell);
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < p.x.size(); ++k) nearest = std::min(nearest, std::hypot(p.x[k] - cx, p.y[k] - cy));
      EXPECT_EQ(std::isnan(idw.height_m(column, row)), nearest > 1.0) << cx << " " << cy;
    }
}

TEST(SurfaceInterpolation, BadPointsAreCountedAndSkipped) {
  const auto plane = [](double x, double y) { return 0.2 * x - 0.1 * y; };
  const Points clean = lattice(0.0, 5.0, 0.0, 5.0, 0.5, plane);
  Points dirty = clean;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  dirty.add(nan, 1.0, 0.0);
  dirty.add(1.0, 1.0, nan);
  dirty.add(2.0, 2.0, inf);
  dirty.add(3.0, 3.0, 50.0, -1.0);
  dirty.add(3.0, 3.0, 50.0, 0.0);
  dirty.add(3.0, 3.0, 50.0, nan);
  SurfaceInterpolator a({}, GridGeometry{kRes}), b({}, GridGeometry{kRes});
  a.interpolate(clean.view());
  b.interpolate(dirty.view());
  EXPECT_EQ(b.counts().points_invalid, 6u);
  EXPECT_EQ(b.counts().points_used, clean.x.size());
  ASSERT_EQ(a.columns(), b.columns());
  ASSERT_EQ(a.rows(), b.rows());
  for (int row = 0; row < a.rows(); ++row)
    for (int column = 0; column < a.columns(); ++column) {
      const float ha = a.height_m(column, row), hb = b.height_m(column, row);
      EXPECT_TRUE((std::isnan(ha) && std::isnan(hb)) || ha == hb);
    }
  // Spans of unequal lengths: only the complete points are read.
  Points ragged = clean;
  ragged.z.pop_back();
  SurfaceInterpolator c({}, GridGeometry{kRes});
  c.interpolate(ragged.view());
  EXPECT_EQ(c.counts().points_used, clean.x.size() - 1);
  EXPECT_EQ(c.counts().points_over_cap, 1u);
}

TEST(SurfaceInterpolation, CapsBoundTheWorkAndFramesDoNotAllocate) {
  SurfaceInterpolationConfig c;
  c.max_points = 200;
  c.max_cells = 1000;
  SurfaceInterpolator idw(c, GridGeometry{kRes});
  const Points p = lattice(0.0, 10.0, 0.0, 10.0, 0.5, [](double x, double) { return x; });  // 441 points
  core::ScopedAllocationFreeze freeze;
  idw.interpolate(p.view());
  idw.interpolate(p.view());
  EXPECT_EQ(freeze.allocations(), 0u);
  EXPECT_EQ(idw.counts().points_used, 200u);
  EXPECT_EQ(idw.counts().points_over_cap, 241u);
  EXPECT_LE(static_cast<long>(idw.columns()) * idw.rows(), 1000);
  EXPECT_GT(idw.counts().cells_over_cap, 0u);
}

TEST(SurfaceInterpolation, CellsLandInTheTileMap) {
  auto store = TileStore::open(testing::fresh_dir("surface"), GridGeometry{kRes});
  ASSERT_TRUE(store.ok()) << store.error().message;
  TileMapConfig config;
  config.grid = GridGeometry{kRes};
  config.pool.byte_budget = 8 * sizeof(Tile);
  auto created = TileMap::create(config, *store.value());
  ASSERT_TRUE(created.ok()) << created.error().message;
  TileMap& map = *created.value();
  map.prefetch_around(5.0, 5.0, 10.0);
  map.pool().service_io(1000);
  map.pool().poll();

  const auto plane = [](double x, double y) { return 12.0 + 0.1 * x + 0.05 * y; };
  const Points p = lattice(0.0, 10.0, 0.0, 10.0, 0.5, plane);
  SurfaceInterpolator idw({}, config.grid);
  idw.interpolate(p.view());
  idw.feed(map, core::Timestamp{5});
  EXPECT_EQ(idw.counts().cells_fed, idw.counts().cells_interpolated);
  EXPECT_EQ(map.counters().cell_updates_deferred, 0u);
  EXPECT_GT(idw.counts().cells_fed, 9000u);
  // Inside the footprint the DSM follows the plane to a fraction of its rise over one point spacing.
  for (double y = 0.5; y < 9.6; y += 0.7)
    for (double x = 0.5; x < 9.6; x += 0.9) {
      const TileMap::CellValue v = map.at(x, y);
      ASSERT_TRUE(v.resident);
      const CellIndex cell = config.grid.cell_of(x, y);
      EXPECT_NEAR(static_cast<double>(v.height_m), plane(config.grid.cell_centre_x_m(cell), config.grid.cell_centre_y_m(cell)), 0.02);
      EXPECT_GT(v.variance_m2, 0.0f);
    }
}

}  // namespace
}  // namespace strata::mapper

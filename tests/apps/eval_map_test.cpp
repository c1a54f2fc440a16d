// strata eval map's evaluator (apps/map_evaluation.hpp) on synthetic maps of the seeded field with
// known errors: a DSM with a bias and noise written through the TileMap, and an orthophoto of the true
// ground texture shifted by a known offset around a few check targets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <set>
#include <vector>

#include "strata/apps/map_evaluation.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/core/random.hpp"
#include "strata/mapper/tile_map.hpp"

namespace strata::apps {
namespace {

using sim::world::CheckPoint;
using sim::world::FieldWorld;

constexpr double kRes_m = 0.15;
constexpr double kBias_m = 0.20, kNoise_m = 0.10;
constexpr double kShiftX_m = 0.30, kShiftY_m = -0.20;
constexpr double kDsmHalf_m = 10.0;    // the DSM square around the first check point
constexpr double kOrthoHalf_m = 8.0;   // the ortho squares around the shifted targets
const int kShiftedIds[] = {0, 5, 13};

std::filesystem::path fresh_dir(const char* name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::path(::testing::TempDir()) / "strata_eval_map" / (std::string(info->name()) + "." + name);
  std::filesystem::remove_all(dir);
  return dir;
}

// The true top surface, as the evaluator defines it: a ray straight down from high above.
double surface_z(const FieldWorld& w, double x, double y) {
  const Eigen::Vector3d origin(x, y, 500.0);
  const auto hit = w.raycast(origin, -Eigen::Vector3d::UnitZ(), 1000.0);
  EXPECT_TRUE(hit.has_value());
  return hit ? origin.z() - hit->range_m : 0.0;
}

// The ground as a camera pixel of one cell sees it: the albedo averaged over 5 x 5 points of the cell,
// looked up kShift earlier so that everything appears moved by +kShift.
std::uint8_t shifted_grey(const FieldWorld& w, double x0, double y0) {
  double sum = 0.0;
  for (int b = 0; b < 5; ++b) {
    for (int a = 0; a < 5; ++a) {
      sum += w.ground_albedo(x0 + (a + 0.5) * kRes_m / 5.0 - kShiftX_m, y0 + (b + 0.5) * kRes_m / 5.0 - kShiftY_m);
    }
  }
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(sum / 25.0, 0.0, 1.0)));
}

class EvalMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto scenario = SimScenario::create(ScenarioConfig{"field", ""}, 1);
    ASSERT_TRUE(scenario.ok()) << scenario.error().message;
    scenario_ = std::move(scenario).value();
    field_ = dynamic_cast<const FieldWorld*>(&scenario_->world());
    ASSERT_NE(field_, nullptr);
    ASSERT_GT(field_->check_points().size(), 13u);
  }

  const CheckPoint& point(int id) const { return field_->check_points()[static_cast<std::size_t>(id)]; }

  // DSM cells in a square around check point 0, each at the true surface + bias + noise, through the
  // TileMap; returns the errors written.
  std::vector<double> write_dsm(mapper::TileStore& store) const {
    mapper::TileMapConfig config;
    config.grid = mapper::GridGeometry{kRes_m};
    config.pool.byte_budget = std::size_t{16} << 20;
    auto created = mapper::TileMap::create(config, store);
    EXPECT_TRUE(created.ok());
    if (!created.ok()) return {};
    mapper::TileMap& map = *created.value();
    core::Rng rng(7);
    const Eigen::Vector3d c = point(0).p_world_m;
    std::vector<double> errors;
    const int half = static_cast<int>(kDsmHalf_m / kRes_m);
    const mapper::CellIndex centre = config.grid.cell_of(c.x(), c.y());
    for (int dj = -half; dj <= half; ++dj) {
      for (int di = -half; di <= half; ++di) {
        const mapper::CellIndex cell{centre.i + di, centre.j + dj};
        const double x = config.grid.cell_centre_x_m(cell), y = config.grid.cell_centre_y_m(cell);
        const double e = kBias_m + rng.normal(0.0, kNoise_m);
        const double z = surface_z(*field_, x, y) + e;
        for (int attempt = 0; attempt < 2 && map.at(x, y).height_count == 0; ++attempt) {
          map.integrate_height(x, y, z, 0.01, core::Timestamp::from_seconds(1.0));
          map.pool().service_io(64);  // the tile was not in memory: load it, then write again
          map.pool().poll();
        }
        EXPECT_EQ(map.at(x, y).height_count, 1) << x << " " << y;
        // What the evaluator will see: the float the tile holds.
        errors.push_back(static_cast<double>(static_cast<float>(z)) - surface_z(*field_, x, y));
      }
    }
    EXPECT_TRUE(map.pool().flush_all_blocking().ok());
    return errors;
  }

  // Orthophoto colour in squares around the shifted targets, written into the stored tiles.
  void write_ortho(mapper::TileStore& store) const {
    const mapper::GridGeometry grid{kRes_m};
    const int half = static_cast<int>(kOrthoHalf_m / kRes_m);
    struct Box {
      mapper::CellIndex lo, hi;
    };
    std::vector<Box> boxes;
    std::set<std::pair<int, int>> keys;
    for (const int id : kShiftedIds) {
      const mapper::CellIndex c = grid.cell_of(point(id).p_world_m.x(), point(id).p_world_m.y());
      const Box b{{c.i - half, c.j - half}, {c.i + half, c.j + half}};
      boxes.push_back(b);
      for (const mapper::CellIndex corner : {b.lo, b.hi, mapper::CellIndex{b.lo.i, b.hi.j}, mapper::CellIndex{b.hi.i, b.lo.j}}) {
        keys.insert({mapper::tile_of(corner).ix, mapper::tile_of(corner).iy});
      }
    }
    auto tile = std::make_unique<mapper::Tile>();
    for (const auto& [ix, iy] : keys) {
      const mapper::TileKey key{ix, iy};
      ASSERT_NE(store.read(key, *tile), mapper::TileLoad::damaged);
      const mapper::CellIndex first = mapper::first_cell(key);
      for (int k = 0; k < mapper::kTileCellCount; ++k) {
        const mapper::CellIndex cell{first.i + k % mapper::kTileEdgeCells, first.j + k / mapper::kTileEdgeCells};
        const bool inside = std::any_of(boxes.begin(), boxes.end(), [&](const Box& b) {
          return cell.i >= b.lo.i && cell.i <= b.hi.i && cell.j >= b.lo.j && cell.j <= b.hi.j;
        });
        if (!inside) continue;
        const auto u = static_cast<std::size_t>(k);
        const std::uint8_t g = shifted_grey(*field_, static_cast<double>(cell.i) * kRes_m, static_cast<double>(cell.j) * kRes_m);
        for (std::size_t b = 0; b < 3; ++b) tile->ortho.rgb[3 * u + b] = g;
        tile->ortho.nadir_quality[u] = 240;
        tile->ortho.observations[u] = 1;
      }
      ASSERT_TRUE(store.write(key, *tile).ok());
    }
  }

  std::unique_ptr<SimScenario> scenario_;
  const FieldWorld* field_ = nullptr;
};

TEST_F(EvalMapTest, RecoversDsmBiasAndRmseAndOrthoShift) {
  const auto dir = fresh_dir("map");
  std::vector<double> written;
  {
    auto opened = mapper::TileStore::open(dir, mapper::GridGeometry{kRes_m}, kSimWorldOrigin);
    ASSERT_TRUE(opened.ok()) << opened.error().message;
    written = write_dsm(*opened.value());
    ASSERT_FALSE(written.empty());
    write_ortho(*opened.value());
  }  // closed: the evaluation opens the directory as strata eval map does

  auto store = mapper::TileStore::open_existing(dir);
  ASSERT_TRUE(store.ok()) << store.error().message;
  auto frames = MapWorldFrames::create(store.value()->georeference()->anchor, kSimWorldOrigin);
  ASSERT_TRUE(frames.ok());
  ASSERT_TRUE(frames.value().identity());
  const auto result = evaluate_map(*store.value(), *field_, field_->check_points(), frames.value());
  ASSERT_TRUE(result.ok()) << result.error().message;
  const MapEvaluation& e = result.value();

  // DSM: exactly the errors written, and close to the model's bias and RMSE.
  const double written_at_point = written[written.size() / 2];  // the centre cell, check point 0's
  const ErrorStats expected = error_stats(written);
  EXPECT_EQ(e.dsm.cells_with_height, expected.count);
  EXPECT_EQ(e.dsm.cells_without_truth, 0u);
  EXPECT_EQ(e.dsm.error.count, expected.count);
  EXPECT_NEAR(e.dsm.error.mean_m, expected.mean_m, 1e-6);
  EXPECT_NEAR(e.dsm.error.rmse_m, expected.rmse_m, 1e-6);
  EXPECT_NEAR(e.dsm.error.p95_abs_m, expected.p95_abs_m, 1e-6);
  EXPECT_NEAR(e.dsm.error.mean_m, kBias_m, 0.05);
  EXPECT_NEAR(e.dsm.error.rmse_m, std::hypot(kBias_m, kNoise_m), 0.05);
  // On the 5 m grid: about one cell in (5 m / resolution)^2, with the same bias.
  const double grid_share = std::pow(kRes_m / 5.0, 2);
  EXPECT_NEAR(static_cast<double>(e.dsm.error_5m_grid.count), static_cast<double>(expected.count) * grid_share,
              0.3 * static_cast<double>(expected.count) * grid_share + 2.0);
  EXPECT_GT(e.dsm.error_5m_grid.count, 0u);
  EXPECT_NEAR(e.dsm.error_5m_grid.mean_m, kBias_m, 0.3);
  ASSERT_EQ(e.check_dz.count, 1u);
  ASSERT_TRUE(e.points[0].dsm_dz_m.has_value());
  // The cell centre's error, seen from the target centre up to 0.11 m away on gently sloping ground.
  EXPECT_NEAR(*e.points[0].dsm_dz_m, written_at_point, 0.01);

  // Orthophoto: the shifted targets found at the shift, the others not in the map at all.
  ASSERT_EQ(e.points.size(), field_->check_points().size());
  for (const CheckPointResult& p : e.points) {
    const bool shifted = std::find(std::begin(kShiftedIds), std::end(kShiftedIds), p.id) != std::end(kShiftedIds);
    if (!shifted) {
      EXPECT_FALSE(p.in_coverage) << "point " << p.id;
      EXPECT_FALSE(p.found) << "point " << p.id;
      EXPECT_EQ(p.reason, "outside the orthophoto's coverage") << "point " << p.id;
      continue;
    }
    EXPECT_TRUE(p.in_coverage) << "point " << p.id;
    EXPECT_TRUE(p.found) << "point " << p.id << ": " << p.reason;
    EXPECT_NEAR(p.dx_m, kShiftX_m, 0.05) << "point " << p.id;
    EXPECT_NEAR(p.dy_m, kShiftY_m, 0.05) << "point " << p.id;
    EXPECT_GT(p.score, 0.9) << "point " << p.id;
  }
  EXPECT_EQ(e.ortho_in_coverage, 3u);
  EXPECT_EQ(e.ortho_found, 3u);
  EXPECT_NEAR(e.ortho_rmse_m, std::hypot(kShiftX_m, kShiftY_m), 0.05);
  EXPECT_NEAR(e.ortho_mean_dx_m, kShiftX_m, 0.05);
  EXPECT_NEAR(e.ortho_mean_dy_m, kShiftY_m, 0.05);
}

TEST_F(EvalMapTest, ATargetWithoutItsPatternIsNotFound) {
  // Colour over a target's area, but a flat grey one: covered, nothing to match.
  const auto dir = fresh_dir("map");
  auto opened = mapper::TileStore::open(dir, mapper::GridGeometry{kRes_m}, kSimWorldOrigin);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  mapper::TileStore& store = *opened.value();
  const mapper::GridGeometry grid{kRes_m};
  const mapper::CellIndex c = grid.cell_of(point(3).p_world_m.x(), point(3).p_world_m.y());
  const mapper::TileKey key = mapper::tile_of(c);
  auto tile = std::make_unique<mapper::Tile>();
  mapper::clear_tile(*tile);
  core::Rng rng(3);
  for (std::size_t k = 0; k < static_cast<std::size_t>(mapper::kTileCellCount); ++k) {
    const auto g = static_cast<std::uint8_t>(std::clamp(120.0 + rng.normal(0.0, 3.0), 0.0, 255.0));
    for (std::size_t b = 0; b < 3; ++b) tile->ortho.rgb[3 * k + b] = g;
    tile->ortho.nadir_quality[k] = 240;
  }
  ASSERT_TRUE(store.write(key, *tile).ok());
  auto frames = MapWorldFrames::create(std::nullopt, kSimWorldOrigin);
  ASSERT_TRUE(frames.ok());
  const auto result = evaluate_map(store, *field_, field_->check_points(), frames.value());
  ASSERT_TRUE(result.ok()) << result.error().message;
  const CheckPointResult& p = result.value().points[3];
  EXPECT_TRUE(p.in_coverage);
  EXPECT_FALSE(p.found);
  EXPECT_EQ(p.reason.rfind("weak", 0), 0u) << p.reason;
  EXPECT_EQ(result.value().ortho_found, 0u);
  EXPECT_EQ(result.value().dsm.cells_with_height, 0u);
  EXPECT_EQ(result.value().dsm.error.count, 0u);
}

TEST_F(EvalMapTest, AMapWithoutTilesIsAnError) {
  const auto dir = fresh_dir("empty");
  auto opened = mapper::TileStore::open(dir, mapper::GridGeometry{kRes_m});
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  auto frames = MapWorldFrames::create(std::nullopt, kSimWorldOrigin);
  ASSERT_TRUE(frames.ok());
  const auto result = evaluate_map(*opened.value(), *field_, field_->check_points(), frames.value());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find(dir.string()), std::string::npos) << result.error().message;
}

TEST(MapWorldFramesTest, ConvertsBetweenDifferentOrigins) {
  // A map anchored 0.001 deg east of the world origin: about 75 m east at 47.4 deg north.
  mapper::GeodeticAnchor east = kSimWorldOrigin;
  east.longitude_deg += 0.001;
  auto frames = MapWorldFrames::create(east, kSimWorldOrigin);
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_FALSE(frames.value().identity());
  const double east_m = 0.001 * std::numbers::pi / 180.0 * 6378137.0 * std::cos(kSimWorldOrigin.latitude_deg * std::numbers::pi / 180.0);
  const Eigen::Vector3d p(10.0, 20.0, 3.0);
  const Eigen::Vector3d in_map = frames.value().world_to_map(p);
  EXPECT_NEAR(in_map.x(), p.x() - east_m, 0.5);
  EXPECT_NEAR(in_map.y(), p.y(), 0.01);
  EXPECT_NEAR(in_map.z(), p.z(), 0.01);
  EXPECT_LT((frames.value().map_to_world(in_map) - p).norm(), 1e-6);
}

}  // namespace
}  // namespace strata::apps

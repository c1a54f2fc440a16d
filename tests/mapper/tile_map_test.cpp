#include "strata/mapper/tile_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <iterator>
#include <vector>

#include "mapper_test_support.hpp"
#include "strata/core/alloc_guard.hpp"

namespace strata::mapper {
namespace {

using testing::fresh_dir;

constexpr double kRes = 0.1;

struct MapUnderTest {
  std::unique_ptr<TileStore> store;
  std::unique_ptr<TileMap> map;

  explicit MapUnderTest(const std::filesystem::path& dir, std::size_t slots = 16) {
    auto s = TileStore::open(dir, GridGeometry{kRes});
    EXPECT_TRUE(s.ok()) << s.error().message;
    store = std::move(s).value();
    TileMapConfig config;
    config.grid = GridGeometry{kRes};
    config.pool.byte_budget = (slots + 2) * sizeof(Tile);
    auto m = TileMap::create(config, *store);
    EXPECT_TRUE(m.ok()) << m.error().message;
    map = std::move(m).value();
  }
  void settle() {
    map->pool().service_io(1000);
    map->pool().poll();
  }
};

// A fan of rays from (0.05, 0.05) to a wall at x = 5 m, y in [-2, 2].
struct WallScan {
  std::vector<float> x, y;
  std::vector<std::uint8_t> hit;
  WallScan() {
    for (int k = 0; k <= 80; ++k) {
      x.push_back(5.0f);
      y.push_back(-2.0f + 0.05f * static_cast<float>(k));
      hit.push_back(1);
    }
  }
  PlanarRaysView view() const { return {0.05, 0.05, x, y, hit}; }
};

TEST(TileMap, RaysMarkTheWallOccupiedTheWayFreeAndBeyondUnknown) {
  MapUnderTest m(fresh_dir("rays"));
  const WallScan scan;
  m.map->prefetch_around(0.0, 0.0, 10.0);
  m.settle();
  for (int k = 0; k < 3; ++k) m.map->integrate_rays(scan.view(), core::Timestamp{k * 100'000'000LL});
  EXPECT_EQ(m.map->counters().rays_integrated, 3u * 81u);
  EXPECT_EQ(m.map->counters().cell_updates_deferred, 0u);
  EXPECT_GT(m.map->at(5.05, 0.05).log_odds_milli, 2000);
  EXPECT_GT(m.map->at(5.05, -1.95).log_odds_milli, 2000);
  EXPECT_LT(m.map->at(2.55, 0.05).log_odds_milli, -1000);
  EXPECT_EQ(m.map->at(6.05, 0.05).log_odds_milli, 0);
  EXPECT_EQ(m.map->at(-3.0, 0.05).log_odds_milli, 0);
  EXPECT_TRUE(std::isnan(m.map->at(2.55, 0.05).height_m));  // occupancy does not touch elevation
}

TEST(TileMap, UpdatesOnTilesNotInMemoryAreDeferredAndCounted) {
  MapUnderTest m(fresh_dir("deferred"));
  const WallScan scan;
  m.map->integrate_rays(scan.view(), core::Timestamp{1});
  EXPECT_GT(m.map->counters().cell_updates_deferred, 0u);
  EXPECT_EQ(m.map->counters().cell_updates, 0u);
  m.settle();
  m.map->integrate_rays(scan.view(), core::Timestamp{2});
  EXPECT_GT(m.map->counters().cell_updates, 0u);
  EXPECT_GT(m.map->at(5.05, 0.05).log_odds_milli, 0);
}

TEST(TileMap, NonFiniteInputIsCountedNotIntegrated) {
  MapUnderTest m(fresh_dir("nan"));
  WallScan scan;
  scan.x[3] = std::nanf("");
  m.map->integrate_rays({std::nan(""), 0.0, scan.x, scan.y, scan.hit}, core::Timestamp{1});
  EXPECT_EQ(m.map->counters().samples_outside_map, 81u);
  m.map->integrate_rays(scan.view(), core::Timestamp{2});
  EXPECT_EQ(m.map->counters().samples_outside_map, 82u);
  std::vector<std::uint16_t> depth(16 * 12, 2000);
  const DepthImageView image{16, 12, 16, 10.0, 10.0, 8.0, 6.0, 0.001, depth};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation().x() = std::numeric_limits<double>::infinity();
  m.map->integrate_depth(image, pose, core::Timestamp{3});
  EXPECT_EQ(m.map->counters().samples_outside_map, 82u + 16u * 12u);
  EXPECT_EQ(m.map->counters().depth_points_used, 0u);
}

// A nadir depth camera at 5 m over flat ground at z = 0, with a 2 m box under the image centre.
struct NadirScene {
  int width = 64, height = 48;
  std::vector<std::uint16_t> depth;
  NadirScene() : depth(static_cast<std::size_t>(width * height), 5000) {
    for (int v = 20; v < 28; ++v)
      for (int u = 28; u < 36; ++u) depth[static_cast<std::size_t>(v * width + u)] = 3000;
    depth[0] = 0;      // no depth
    depth[1] = 60000;  // beyond the maximum range
  }
  // 6.25 cm per pixel on the ground, finer than the 10 cm cells: every cell in the footprint is hit.
  DepthImageView view() const { return {width, height, width, 80.0, 80.0, 32.0, 24.0, 0.001, depth}; }
  static Eigen::Isometry3d T_map_camera(double x_m, double y_m) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d R;
    R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // camera z down, x east, y south
    T.linear() = R;
    T.translation() = Eigen::Vector3d(x_m, y_m, 5.0);
    return T;
  }
};

TEST(TileMap, ADepthFrameBuildsTheGroundAndTheBoxWithObstacles) {
  MapUnderTest m(fresh_dir("depth"));
  const NadirScene scene;
  m.map->prefetch_around(0.0, 0.0, 10.0);
  m.settle();
  m.map->integrate_depth(scene.view(), NadirScene::T_map_camera(0.0, 0.0), core::Timestamp{5});
  EXPECT_EQ(m.map->counters().depth_points_invalid, 2u);
  EXPECT_EQ(m.map->counters().depth_points_used, 64u * 48u - 2u);
  // Ground: the footprint is 5 m * 64 / 80 = 4 m wide; well inside it, height 0.
  const auto ground = m.map->at(-1.5, 1.0);
  EXPECT_NEAR(ground.height_m, 0.0f, 1e-4f);
  EXPECT_GE(ground.height_count, 1);
  EXPECT_EQ(ground.log_odds_milli, 0);  // below the flight slice: not an obstacle
  // The box top at 2 m: inside the slice, so an obstacle too.
  const auto box = m.map->at(0.05, -0.05);
  EXPECT_NEAR(box.height_m, 2.0f, 1e-4f);
  EXPECT_GT(box.log_odds_milli, 0);
}

// The same scene seen from below (a camera at z = 0 looking up at a ceiling 5 m up, with a box hanging
// to 3 m): with max_height_above_camera_m = 0 nothing gives a height, the box is an obstacle all the same.
TEST(TileMap, DepthPointsAboveTheCameraGiveNoHeightButMarkObstacles) {
  const auto dir = fresh_dir("overhead");
  auto store = TileStore::open(dir, GridGeometry{kRes});
  ASSERT_TRUE(store.ok());
  TileMapConfig config;
  config.grid = GridGeometry{kRes};
  config.pool.byte_budget = 18 * sizeof(Tile);
  config.depth.max_height_above_camera_m = 0.0;
  auto map = TileMap::create(config, *store.value());
  ASSERT_TRUE(map.ok());
  map.value()->prefetch_around(0.0, 0.0, 10.0);
  map.value()->pool().service_io(1000);
  map.value()->pool().poll();
  const NadirScene scene;
  map.value()->integrate_depth(scene.view(), Eigen::Isometry3d::Identity(), core::Timestamp{5});
  EXPECT_EQ(map.value()->counters().depth_points_overhead, 64u * 48u - 2u);
  EXPECT_EQ(map.value()->at(-1.5, 1.0).height_count, 0);
  const auto box = map.value()->at(0.05, 0.05);
  EXPECT_EQ(box.height_count, 0);
  EXPECT_GT(box.log_odds_milli, 0);  // the box's underside at 3 m is in the flight slice
}

// Flies a straight line east from x = 0, scanning a wall on each side (y = -2 and 2 m), with the I/O
// side serviced as its task would be. The rays are allocated once, so flying allocates nothing.
struct Corridor {
  std::vector<float> x = std::vector<float>(181), y = std::vector<float>(181);
  std::vector<std::uint8_t> hit = std::vector<std::uint8_t>(181, 1);

  void fly(MapUnderTest& m, double length_m, int scans_per_m) {
    m.map->prefetch_around(12.0, 0.0, 14.0);
    m.settle();
    const int scans = static_cast<int>(length_m * scans_per_m);
    for (int s = 0; s < scans; ++s) {
      const double px = s / static_cast<double>(scans_per_m);
      for (std::size_t k = 0; k <= 180; ++k) {
        const double a = (static_cast<double>(k) - 90.0) * M_PI / 180.0 * 0.9;
        x[k] = static_cast<float>(px + 0.6 * std::tan(a));  // within 3.8 m of the vehicle
        y[k] = k < 90 ? -2.0f : 2.0f;
      }
      m.map->prefetch_around(px + 12.0, 0.0, 14.0);
      m.map->integrate_rays({px, 0.0, x, y, hit}, core::Timestamp{s * 100'000'000LL});
      m.map->pool().poll();
      if (s % 20 == 0) m.map->pool().flush_dirty(1);
      m.map->pool().service_io(4);
    }
  }
};

TEST(TileMap, ALongFlightInASmallBudgetKeepsEveryTileOnDisk) {
  const auto dir = fresh_dir("long");
  {
    MapUnderTest m(dir, 8);
    Corridor().fly(m, 1000.0, 5);
    ASSERT_TRUE(m.map->pool().flush_all_blocking().ok());
    EXPECT_GT(m.map->pool().counters().tiles_evicted, 30u);
    // Prefetch ran ahead, so nothing waited for a tile.
    EXPECT_EQ(m.map->counters().cell_updates_deferred, 0u);
  }
  // Reopen: the walls are there all along the corridor, read back from the store.
  MapUnderTest again(dir, 8);
  for (double x = 10.0; x < 990.0; x += 97.3) {
    again.map->prefetch_around(x, 0.0, 1.0);
    again.settle();
    EXPECT_GT(again.map->at(x, 2.05).log_odds_milli, 0) << "x " << x;
    EXPECT_LT(again.map->at(x, 0.05).log_odds_milli, 0) << "x " << x;
  }
  EXPECT_EQ(again.store->counters().tiles_damaged, 0u);
}

TEST(TileMap, TheSameInputGivesBitIdenticalTiles) {
  std::vector<std::vector<char>> files;
  for (int run = 0; run < 2; ++run) {
    const auto dir = fresh_dir("det" + std::to_string(run));
    MapUnderTest m(dir, 6);
    Corridor().fly(m, 200.0, 5);
    const NadirScene scene;
    m.map->prefetch_around(190.0, 0.0, 8.0);
    m.settle();
    m.map->integrate_depth(scene.view(), NadirScene::T_map_camera(190.0, 0.0), core::Timestamp{7'000'000'000});
    ASSERT_TRUE(m.map->pool().flush_all_blocking().ok());
    std::vector<char> all;
    for (int ix = -2; ix < 10; ++ix) {
      for (int iy = -2; iy < 2; ++iy) {
        std::ifstream in(m.store->tile_path({ix, iy}), std::ios::binary);
        all.insert(all.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      }
    }
    files.push_back(std::move(all));
  }
  ASSERT_GT(files[0].size(), 1000u);
  EXPECT_EQ(files[0], files[1]);
}

TEST(TileMap, SteadyStateMappingAllocatesNothing) {
  MapUnderTest m(fresh_dir("alloc"), 6);
  Corridor corridor;
  const NadirScene scene;
  corridor.fly(m, 60.0, 5);  // warm-up: every path (load, evict, flush) taken
  std::uint64_t allocations = 0;
  {
    core::ScopedAllocationFreeze freeze;
    corridor.fly(m, 400.0, 5);
    for (int k = 0; k < 20; ++k) m.map->integrate_depth(scene.view(), NadirScene::T_map_camera(395.0, 0.0), core::Timestamp{k});
    allocations = core::AllocationGuard::allocations_since_freeze();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(m.map->pool().counters().tiles_evicted, 10u);
}

}  // namespace
}  // namespace strata::mapper

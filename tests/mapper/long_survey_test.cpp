// Issue 7, memory: a 10 km survey flown over a 1.5 km x 0.56 km area with a 64 MiB tile budget. The
// pool holds fewer tiles than the flight covers (60 of 128 m), so tiles are evicted to the store and
// read back when a later line passes them again. Resident memory must stay flat (the pool is
// preallocated; nothing grows with the distance flown), and once flushed the store must hold every
// tile the flight touched, each cell with the height it was given.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include "mapper_test_support.hpp"
#include "strata/mapper/tile_map.hpp"

namespace strata::mapper {
namespace {

constexpr double kRes = 0.5;             // survey DSM cells
constexpr double kSwathHalf_m = 40.0;    // across the track
constexpr double kLineLength_m = 1500.0;
constexpr double kLineSpacing_m = 80.0;  // swaths just touch
constexpr int kLines = 7;                // 7 x 1.5 km plus the turns: about 10.5 km

double truth_height_m(double x, double y) { return 3.0 * std::sin(x / 97.0) * std::cos(y / 61.0) + 0.001 * x; }

std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // the sanitizers' own bookkeeping grows the resident set
#else
constexpr bool kSanitized = false;
#endif

TEST(LongSurvey, TenKilometresInA64MiBBudgetKeepMemoryFlatAndEveryTileOnDisk) {
  const auto dir = testing::fresh_dir("survey");
  auto store = TileStore::open(dir, GridGeometry{kRes});
  ASSERT_TRUE(store.ok()) << store.error().message;
  TileMapConfig config;
  config.grid = GridGeometry{kRes};
  config.pool.byte_budget = std::size_t{64} << 20;
  auto created = TileMap::create(config, *store.value());
  ASSERT_TRUE(created.ok()) << created.error().message;
  TileMap& map = *created.value();
  EXPECT_LE(map.pool().resident_bytes(), config.pool.byte_budget);

  std::set<std::pair<std::int32_t, std::int32_t>> touched;
  double flown_m = 0.0;
  std::size_t rss_after_first_line = 0;
  std::int64_t t_cs = 0;
  const auto fly_across = [&](double x, double y_line) {
    map.prefetch_around(x, y_line, 70.0);
    map.pool().service_io(64);
    map.pool().poll();
    for (double dy = -kSwathHalf_m; dy < kSwathHalf_m; dy += kRes) {
      const double y = y_line + dy + 0.5 * kRes;
      map.integrate_height(x, y, truth_height_m(x, y), 0.01, core::Timestamp{++t_cs * 10'000'000});
      const TileKey k = tile_of(config.grid.cell_of(x, y));
      touched.insert({k.ix, k.iy});
    }
  };
  // Every other line, then back for the ones between (the skip-line pattern of a fixed-wing survey,
  // whose turns are wider than the line spacing): the second half flies past tiles evicted long before.
  const int order[kLines] = {0, 2, 4, 6, 1, 3, 5};
  for (int n = 0; n < kLines; ++n) {
    const double y_line = order[n] * kLineSpacing_m;
    const bool eastward = n % 2 == 0;
    for (double s = 0.0; s < kLineLength_m; s += kRes) {
      fly_across(eastward ? s + 0.5 * kRes : kLineLength_m - s - 0.5 * kRes, y_line);
      flown_m += kRes;
    }
    if (n + 1 < kLines) flown_m += std::abs(order[n + 1] - order[n]) * kLineSpacing_m;  // the turn
    if (n == 0) rss_after_first_line = resident_bytes();
  }
  EXPECT_GT(flown_m, 10'000.0);
  // The budget was binding: tiles went to the store, and the next line read them back.
  EXPECT_GT(map.pool().counters().tiles_evicted, 20u);
  EXPECT_GT(store.value()->counters().tiles_read, 10u);
  EXPECT_GT(touched.size(), map.pool().slot_count());
  EXPECT_EQ(map.pool().counters().write_failures, 0u);
  EXPECT_EQ(map.pool().counters().loads_damaged, 0u);
  if (!kSanitized) {
    // Flat: the first line already paid for every buffer; ten more kilometres add (nearly) nothing.
    EXPECT_LT(resident_bytes(), rss_after_first_line + (std::size_t{8} << 20))
        << "resident " << resident_bytes() << " B after the flight, " << rss_after_first_line << " B after the first line";
  }

  ASSERT_TRUE(map.pool().flush_all_blocking().ok());
  const std::vector<TileKey> stored = store.value()->list_tiles();
  EXPECT_EQ(stored.size(), touched.size());
  // Every stored tile reads back whole, with the flown heights in every cell of the swaths.
  auto tile = std::make_unique<Tile>();
  std::size_t cells_checked = 0;
  for (const TileKey& k : stored) {
    ASSERT_EQ(store.value()->read(k, *tile), TileLoad::loaded) << k.ix << "," << k.iy;
    const CellIndex first = first_cell(k);
    for (int row = 0; row < kTileEdgeCells; row += 7) {
      for (int col = 0; col < kTileEdgeCells; col += 7) {
        const CellIndex cell{first.i + col, first.j + row};
        const double x = config.grid.cell_centre_x_m(cell), y = config.grid.cell_centre_y_m(cell);
        const bool flown = x > 0.0 && x < kLineLength_m && y > -kSwathHalf_m && y < (kLines - 1) * kLineSpacing_m + kSwathHalf_m;
        const auto i = static_cast<std::size_t>(offset_in_tile(cell));
        if (!flown) continue;
        ASSERT_EQ(tile->elevation.count[i], 1u) << "cell " << x << ", " << y;
        ASSERT_NEAR(tile->elevation.height_m[i], truth_height_m(x, y), 1e-5) << "cell " << x << ", " << y;
        ++cells_checked;
      }
    }
  }
  EXPECT_GT(cells_checked, 50'000u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace strata::mapper

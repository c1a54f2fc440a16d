// Issue 7, crash safety: a mapping process killed with SIGKILL while it writes tiles, then restarted
// on the same map directory, has lost nothing it had flushed: every tile flushed before the kill reads
// back whole with its data, the tile being written is either its last complete version or absent
// (never garbage), and mapping goes on in the same directory.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>

#include "mapper_test_support.hpp"
#include "strata/mapper/tile_map.hpp"

namespace strata::mapper {
namespace {

constexpr double kRes = 0.5;
constexpr double kPhaseWidth_m = 200.0;  // each phase maps its own strip of x, 200 m wide

// Phase k gives every cell of its strip the height k (phase 0 is never run: 0 means "not written").
void map_phase(TileMap& map, int k, std::int64_t& t) {
  const double x0 = (k - 1) * kPhaseWidth_m;
  for (double x = x0 + 0.25; x < x0 + kPhaseWidth_m; x += 2.0) {
    map.prefetch_around(x, 50.0, 140.0);
    map.pool().service_io(64);
    map.pool().poll();
    for (double y = 0.25; y < 100.0; y += kRes) {
      map.integrate_height(x, y, k, 0.01, core::Timestamp{++t * 10'000'000});
    }
  }
}

std::unique_ptr<TileMap> open_map(TileStore& store) {
  TileMapConfig config;
  config.grid = GridGeometry{kRes};
  config.pool.byte_budget = std::size_t{64} << 20;
  return std::move(TileMap::create(config, store)).value();
}

// The child: phases 1..3 flushed and reported on `report`, then phase 4 over and over until killed,
// writing 'w' before each flush.
[[noreturn]] void run_child(const std::filesystem::path& dir, int report) {
  auto store = std::move(TileStore::open(dir, GridGeometry{kRes})).value();
  auto map = open_map(*store);
  std::int64_t t = 0;
  for (int k = 1; k <= 3; ++k) {
    map_phase(*map, k, t);
    if (!map->pool().flush_all_blocking().ok()) _exit(2);
    const char done = static_cast<char>('0' + k);
    if (::write(report, &done, 1) != 1) _exit(3);
  }
  for (;;) {
    map_phase(*map, 4, t);
    const char w = 'w';
    if (::write(report, &w, 1) != 1) _exit(3);
    (void)map->pool().flush_all_blocking();
  }
}

TEST(CrashRestart, KillNineWhileWritingLosesNothingFlushed) {
  const auto dir = testing::fresh_dir("kill9");
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fds[0]);
    run_child(dir, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  // Wait for the three flushed phases and the start of phase 4's writes, then kill.
  std::string seen;
  char c = 0;
  while (seen.find('w') == std::string::npos && ::read(pipe_fds[0], &c, 1) == 1) seen += c;
  ASSERT_EQ(seen.substr(0, 3), "123") << seen;
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(pipe_fds[0]);
  ASSERT_TRUE(WIFSIGNALED(status));

  // Restart on the same directory.
  auto store = TileStore::open(dir, GridGeometry{kRes});
  ASSERT_TRUE(store.ok()) << store.error().message;
  auto tile = std::make_unique<Tile>();
  const GridGeometry grid{kRes};
  std::size_t checked = 0;
  for (const TileKey& key : store.value()->list_tiles()) {
    const TileLoad load = store.value()->read(key, *tile);
    ASSERT_NE(load, TileLoad::damaged) << "tile " << key.ix << "," << key.iy << " was left damaged";
    ASSERT_EQ(load, TileLoad::loaded);
    const CellIndex first = first_cell(key);
    for (int row = 0; row < kTileEdgeCells; row += 5) {
      for (int col = 0; col < kTileEdgeCells; col += 5) {
        const CellIndex cell{first.i + col, first.j + row};
        const double x = grid.cell_centre_x_m(cell), y = grid.cell_centre_y_m(cell);
        const int phase = static_cast<int>(std::floor(x / kPhaseWidth_m)) + 1;
        const auto i = static_cast<std::size_t>(offset_in_tile(cell));
        // Only every fourth column was mapped (x steps of 2 m at 0.5 m cells).
        const bool mapped = y > 0.0 && y < 100.0 && std::fmod(x - 0.25, 2.0) == 0.0 && phase >= 1 && phase <= 3;
        if (!mapped) continue;
        ASSERT_GE(tile->elevation.count[i], 1u) << "flushed cell " << x << ", " << y << " lost";
        ASSERT_FLOAT_EQ(tile->elevation.height_m[i], static_cast<float>(phase));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000u);
  // Every tile of the three flushed phases is there.
  for (double x = 1.0; x < 3 * kPhaseWidth_m; x += grid.tile_edge_m()) {
    EXPECT_TRUE(store.value()->contains(tile_of(grid.cell_of(x, 50.0)))) << "x " << x;
  }
  // And mapping continues in the same directory.
  auto map = open_map(*store.value());
  std::int64_t t = 1'000'000;
  map_phase(*map, 5, t);
  EXPECT_TRUE(map->pool().flush_all_blocking().ok());
  EXPECT_EQ(map->pool().counters().write_failures, 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace strata::mapper

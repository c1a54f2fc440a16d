// Cost of the 2D SLAM front-end, per scan, with the sensor's period beside it:
//  - BM_FrontEndScan: one RPLIDAR-like scan (800 beams, 10 Hz) through LidarSlam2d::add_scan in steady
//    state on the synthetic ring corridor: points, filters, the local match, insertion as a node and
//    the loop-closure searches that fall on it (the graph is optimised outside, as onboard). The
//    counter headroom = sensor period / time per scan; the issue asks for >= 5.
//  - BM_LocalMatch: the Gauss-Newton refinement alone.
//  - BM_WindowSearch/BranchAndBound vs /Exhaustive: the same search window (1 m, 10 degrees) scored by
//    branch and bound and by trying every candidate at full resolution (the baseline: same best score).
#include "strata/estimator/slam2d/branch_and_bound_matcher.hpp"
#include "strata/estimator/slam2d/grid_refiner.hpp"
#include "strata/estimator/slam2d/lidar_slam2d.hpp"
#include "strata/estimator/slam2d/scan_points.hpp"

#include "slam2d/synthetic_world.hpp"

#include <benchmark/benchmark.h>

#include <memory>

namespace strata::estimator::slam2d {
namespace {

constexpr int kBeams = 800;
constexpr double kPeriod_s = 0.1;
constexpr double kSpeed_mps = 1.0;

std::vector<test::SyntheticScan> ring_scans(int count) {
  const auto world = test::ring_corridor();
  std::vector<test::SyntheticScan> scans;
  unsigned rng = 3;
  for (int i = 0; i < count; ++i) scans.push_back(test::scan_world(world, test::ring_pose(i * kSpeed_mps * kPeriod_s), kBeams, 0.01, rng));
  return scans;
}

Slam2dConfig bench_config(int scans) {
  Slam2dConfig c;
  c.max_scans = scans;
  c.max_nodes = scans;
  c.max_points_per_scan = kBeams;
  c.max_constraints = 10 * scans;
  c.submaps.active_cells = 1024;
  c.submaps.max_submaps = scans / c.submaps.insertions_per_submap + 8;
  c.submaps.finished_arena_cells = 32U << 20;
  c.optimize_every_n_nodes = 0;
  return c;
}

void BM_FrontEndScan(benchmark::State& state) {
  constexpr int kScans = 1400;  // two laps at 1 m/s
  const auto scans = ring_scans(kScans);
  auto slam = std::make_unique<LidarSlam2d>();
  const Slam2dConfig config = bench_config(kScans);
  int i = kScans;
  for (auto _ : state) {
    if (i == kScans) {
      state.PauseTiming();
      (void)slam->init(config);
      i = 0;
      state.ResumeTiming();
    }
    const Pose2d odometry = test::ring_pose(0.0).inverse() * test::ring_pose(i * kSpeed_mps * kPeriod_s);
    benchmark::DoNotOptimize(slam->add_scan(scans[static_cast<std::size_t>(i)].view(i * kPeriod_s), &odometry));
    ++i;
  }
  state.counters["sensor_period_ms"] = kPeriod_s * 1e3;
  state.counters["headroom"] = benchmark::Counter(kPeriod_s * static_cast<double>(state.iterations()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrontEndScan)->Unit(benchmark::kMicrosecond)->Iterations(2800);

struct MatchFixture {
  std::vector<std::uint16_t> storage;
  ProbabilityGrid grid;
  PrecomputationStack stack;
  std::vector<Eigen::Vector2f> points;
  Pose2d truth;

  MatchFixture() : storage(800 * 800) {
    grid.attach(storage, GridLimits{0.05, -20.0, -20.0, 800, 800});
    const auto world = test::ring_corridor();
    const OddsUpdateTable hit(0.55F), miss(0.49F);
    std::vector<std::uint32_t> touched;
    touched.reserve(4U << 20);
    std::vector<Eigen::Vector2f> p;
    p.reserve(kBeams);
    unsigned rng = 1;
    for (int k = 0; k < 40; ++k) {
      const Pose2d T = test::ring_pose(0.2 * k);
      (void)scan_to_points(test::scan_world(world, T, kBeams, 0.01, rng).view(0.0), T, 0.0F, 25.0F, p);
      grid.insert(p, T.translation(), hit, miss, touched);
    }
    stack.reserve(grid.limits().cell_count(), 800, 800, 7);
    (void)stack.build(grid);
    truth = test::ring_pose(4.1);
    std::vector<Eigen::Vector2f> all;
    all.reserve(kBeams);
    (void)scan_to_points(test::scan_world(world, truth, kBeams, 0.01, rng).view(0.0), Pose2d{}, 0.0F, 25.0F, all);
    std::vector<Eigen::Vector2f> scratch;
    scratch.reserve(kBeams);
    points.reserve(kBeams);
    adaptive_voxel_filter(all, 200, 0.5F, points, scratch);
  }
};

void BM_LocalMatch(benchmark::State& state) {
  const MatchFixture f;
  const Pose2d start{f.truth.x_m + 0.05, f.truth.y_m - 0.04, f.truth.yaw_rad + 0.01};
  for (auto _ : state) benchmark::DoNotOptimize(refine_against_grid(f.grid, f.points, start, start, GridRefinerConfig{}));
  state.counters["points"] = static_cast<double>(f.points.size());
}
BENCHMARK(BM_LocalMatch)->Unit(benchmark::kMicrosecond);

constexpr double kWindow_m = 1.0;
constexpr double kWindow_rad = 0.1745;

// depth 7: branch and bound over 2^0..2^6-cell maximum grids; depth 1 has no coarse levels, so it
// scores every candidate at full resolution: the baseline, which must find the same best score.
void BM_WindowSearch(benchmark::State& state, int depth) {
  const MatchFixture f;
  BranchAndBoundMatcher matcher;
  (void)matcher.init(BranchAndBoundConfig{kWindow_m, kWindow_rad, 1024, kBeams}, depth);
  const Pose2d start{f.truth.x_m + 0.4, f.truth.y_m - 0.3, f.truth.yaw_rad + 0.05};
  float score = 0.0F;
  for (auto _ : state) {
    const BranchAndBoundMatch m = matcher.match(f.stack, f.points, start, 0.5F);
    score = m.score;
    benchmark::DoNotOptimize(m);
  }
  state.counters["score"] = static_cast<double>(score);
}
BENCHMARK_CAPTURE(BM_WindowSearch, BranchAndBound, 7)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WindowSearch, Exhaustive, 1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace strata::estimator::slam2d

BENCHMARK_MAIN();

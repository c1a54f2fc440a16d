// 2D SLAM end to end on a synthetic ring corridor: two laps with drifting odometry. The loop closures
// must pull the second lap onto the first, so the error stays near the scan matcher's, far below
// the odometry's; the front-end must not allocate per scan; the same input gives the same output.
#include "strata/core/alloc_guard.hpp"
#include "strata/estimator/slam2d/lidar_slam2d.hpp"
#include "strata/estimator/slam2d/occupancy_render.hpp"

#include "slam2d/synthetic_world.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace strata::estimator::slam2d {
namespace {

constexpr double kStep_m = 0.2;
constexpr int kScans = 650;  // two laps of 65.4 m

struct LoopRun {
  std::vector<test::SyntheticScan> scans;
  std::vector<Pose2d> truth;
  std::vector<Pose2d> odometry;
};

// Odometry that over-reads distance by 2 % and turns 0.4 degrees a metre too much to the left.
LoopRun make_run() {
  const auto world = test::ring_corridor();
  LoopRun run;
  unsigned rng = 12345;
  Pose2d odom = test::ring_pose(0.0);
  Pose2d previous = odom;
  for (int i = 0; i < kScans; ++i) {
    const Pose2d T = test::ring_pose(i * kStep_m);
    if (i > 0) {
      Pose2d step = between(previous, T);
      step.x_m *= 1.02;
      step.y_m *= 1.02;
      step.yaw_rad += 0.007 * kStep_m;
      odom = odom * step;
    }
    previous = T;
    run.truth.push_back(T);
    run.odometry.push_back(odom);
    run.scans.push_back(test::scan_world(world, T, 360, 0.01, rng));
  }
  return run;
}

Slam2dConfig test_config() {
  Slam2dConfig c;
  c.max_scans = kScans;
  c.max_nodes = kScans;
  c.max_points_per_scan = 360;
  c.max_constraints = 8 * kScans;
  c.submaps.active_cells = 1024;
  c.submaps.insertions_per_submap = 25;
  c.submaps.max_submaps = 64;
  c.submaps.finished_arena_cells = 16U << 20;
  c.submaps.precomputation_slots = 4;
  c.loop_search.linear_window_m = 4.0;
  c.loop_min_node_gap = 60;
  c.optimize_every_n_nodes = 30;
  return c;
}

double max_error_m(const LidarSlam2d& slam, const LoopRun& run) {
  // Compare relative to the first pose (the SLAM frame starts at the first scan).
  const Pose2d T_truth_slam = run.truth[0];
  double worst = 0.0;
  for (int i = 0; i < slam.scan_count(); ++i) {
    const Pose2d estimate = T_truth_slam * slam.scan_pose(i);
    worst = std::max(worst, (estimate.translation() - run.truth[static_cast<std::size_t>(i)].translation()).norm());
  }
  return worst;
}

// `stride` 2 feeds every other scan (0.4 m apart): the same two laps and loop closures at half the cost.
std::unique_ptr<LidarSlam2d> run_slam(const LoopRun& run, const Slam2dConfig& config, int stride = 1) {
  auto slam = std::make_unique<LidarSlam2d>();
  EXPECT_TRUE(slam->init(config).ok());
  // Odometry relative to its own start, as a robot's would be.
  const Pose2d T_start_odom = run.odometry[0].inverse();
  for (int i = 0; i < kScans; i += stride) {
    const Pose2d odom = T_start_odom * run.odometry[static_cast<std::size_t>(i)];
    (void)slam->add_scan(run.scans[static_cast<std::size_t>(i)].view(i * 0.2), &odom);
  }
  slam->finish();
  return slam;
}

TEST(LidarSlam2d, ClosesTheLoopOfTwoLapsWithDriftingOdometry) {
  const LoopRun run = make_run();
  double odometry_worst = 0.0;
  const Pose2d T_truth_odom = run.truth[0] * run.odometry[0].inverse();
  for (int i = 0; i < kScans; ++i) {
    odometry_worst = std::max(odometry_worst, ((T_truth_odom * run.odometry[static_cast<std::size_t>(i)]).translation() -
                                               run.truth[static_cast<std::size_t>(i)].translation()).norm());
  }
  const auto slam = run_slam(run, test_config());
  EXPECT_GT(odometry_worst, 3.0);  // the drift is large enough to matter
  EXPECT_GT(slam->counters().loop_closures, 5U);
  EXPECT_LT(max_error_m(*slam, run), 0.15);
  EXPECT_EQ(slam->scan_count(), kScans);

  // The rendered map shows the corridor's outer wall where it is.
  OccupancyImage image;
  ASSERT_TRUE(render_occupancy(*slam, 0.05, 1.0, image));
  const Pose2d T_slam_truth = run.truth[0].inverse();
  int occupied = 0, probed = 0;
  for (double x = -8.0; x <= 8.0; x += 0.5) {
    const Eigen::Vector2d wall = T_slam_truth * Eigen::Vector2d(x, 8.0 + 0.02);
    const Eigen::Vector2i c = image.grid.cell_of(wall);
    float best = 0.0F;
    for (int dy = -3; dy <= 3; ++dy) {  // within 15 cm, the bound on the pose error above
      for (int dx = -1; dx <= 1; ++dx) best = std::max(best, image.grid.probability(c.x() + dx, c.y() + dy));
    }
    occupied += best > 0.6F;
    ++probed;
  }
  EXPECT_GE(occupied, probed * 85 / 100);  // a pillar hides the wall behind it
  const std::vector<std::uint8_t> pgm = encode_pgm(image);
  EXPECT_EQ(std::string(pgm.begin(), pgm.begin() + 2), "P5");
}

TEST(LidarSlam2d, SameInputGivesBitIdenticalPoses) {
  const LoopRun run = make_run();
  // Every other scan, so that the two runs stay inside the test timeout under qemu.
  const auto a = run_slam(run, test_config(), 2);
  const auto b = run_slam(run, test_config(), 2);
  EXPECT_GT(a->counters().loop_closures, 0U);
  ASSERT_EQ(a->scan_count(), b->scan_count());
  for (int i = 0; i < a->scan_count(); ++i) {
    ASSERT_EQ(a->scan_pose(i).x_m, b->scan_pose(i).x_m);
    ASSERT_EQ(a->scan_pose(i).y_m, b->scan_pose(i).y_m);
    ASSERT_EQ(a->scan_pose(i).yaw_rad, b->scan_pose(i).yaw_rad);
  }
}

TEST(LidarSlam2d, TheFrontEndDoesNotAllocatePerScan) {
  const LoopRun run = make_run();
  Slam2dConfig config = test_config();
  config.optimize_every_n_nodes = 0;  // the graph is optimised outside, as a background task would
  LidarSlam2d slam;
  ASSERT_TRUE(slam.init(config).ok());
  const Pose2d T_start_odom = run.odometry[0].inverse();
  std::uint64_t allocations = 0;
  int optimised_at_nodes = 0;
  for (int i = 0; i < kScans; ++i) {
    const Pose2d odom = T_start_odom * run.odometry[static_cast<std::size_t>(i)];
    {
      core::ScopedAllocationFreeze freeze;
      (void)slam.add_scan(run.scans[static_cast<std::size_t>(i)].view(i * 0.2), &odom);
      allocations += freeze.allocations();
    }
    // The background task's share, between scans and outside the count.
    if (slam.node_count() >= optimised_at_nodes + 30) {
      (void)slam.optimise();
      optimised_at_nodes = slam.node_count();
    }
  }
  EXPECT_EQ(allocations, 0U);
  EXPECT_GT(slam.counters().loop_searches, 0U);  // the loop-closure search ran inside, too
  (void)slam.optimise();
  EXPECT_LT(max_error_m(slam, run), 0.15);
}

TEST(LidarSlam2d, BadScansAreCountedNotFatal) {
  Slam2dConfig config = test_config();
  LidarSlam2d slam;
  ASSERT_TRUE(slam.init(config).ok());
  const std::vector<float> nan_ranges(360, std::numeric_limits<float>::quiet_NaN());
  LaserScanView v;
  v.time_s = 1.0;
  v.angle_increment_rad = 0.01F;
  v.range_max_m = 30.0F;
  v.ranges_m = nan_ranges;
  EXPECT_FALSE(slam.add_scan(v, nullptr).accepted);
  EXPECT_EQ(slam.counters().scans_without_points, 1U);
  EXPECT_EQ(slam.counters().non_finite, 360U);
  v.time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(slam.add_scan(v, nullptr).accepted);
  EXPECT_EQ(slam.counters().scans_dropped, 1U);
  // NaN odometry is refused, and the scan is matched from the last pose.
  const LoopRun run = make_run();
  const Pose2d nan_odometry{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  const Slam2dScanResult r = slam.add_scan(run.scans[0].view(2.0), &nan_odometry);
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(std::isfinite(r.T_local_base.x_m));
  EXPECT_EQ(slam.counters().odometry_rejected, 1U);
  Slam2dConfig broken = config;
  broken.loop_sigma.translation_m = 0.0;
  EXPECT_FALSE(LidarSlam2d{}.init(broken).ok());
}

}  // namespace
}  // namespace strata::estimator::slam2d

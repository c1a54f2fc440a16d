// The probability grid, the Gauss-Newton refiner and the branch-and-bound matcher on a synthetic corridor.
#include "strata/estimator/slam2d/branch_and_bound_matcher.hpp"
#include "strata/estimator/slam2d/correlative_matcher.hpp"
#include "strata/estimator/slam2d/grid_refiner.hpp"
#include "strata/estimator/slam2d/precomputation_grid.hpp"
#include "strata/estimator/slam2d/probability_grid.hpp"
#include "strata/estimator/slam2d/scan_points.hpp"

#include "slam2d/synthetic_world.hpp"

#include <gtest/gtest.h>

namespace strata::estimator::slam2d {
namespace {

struct GridFixture {
  std::vector<std::uint16_t> storage;
  ProbabilityGrid grid;
  OddsUpdateTable hit{0.55F};
  OddsUpdateTable miss{0.49F};
  std::vector<std::uint32_t> touched;

  explicit GridFixture(int cells = 800) : storage(static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells)) {
    grid.attach(storage, GridLimits{0.05, -20.0, -20.0, cells, cells});
    touched.reserve(4U << 20);
  }

  // Inserts `times` scans of the world from each pose.
  void map(const std::vector<test::Segment>& world, const std::vector<Pose2d>& poses, int times = 5) {
    unsigned rng = 7;
    std::vector<Eigen::Vector2f> points;
    points.reserve(2048);
    for (int k = 0; k < times; ++k) {
      for (const Pose2d& T : poses) {
        const test::SyntheticScan s = test::scan_world(world, T, 720, 0.01, rng);
        (void)scan_to_points(s.view(0.0), T, 0.0F, 25.0F, points);
        grid.insert(points, T.translation(), hit, miss, touched);
      }
    }
  }
};

std::vector<Eigen::Vector2f> scan_points_from(const std::vector<test::Segment>& world, const Pose2d& T_world_laser) {
  unsigned rng = 99;
  const test::SyntheticScan s = test::scan_world(world, T_world_laser, 720, 0.01, rng);
  std::vector<Eigen::Vector2f> points;
  points.reserve(1024);
  (void)scan_to_points(s.view(0.0), Pose2d{}, 0.0F, 25.0F, points);
  return points;
}

TEST(ProbabilityGrid, HitsBecomeOccupiedAndRaysFree) {
  GridFixture f;
  const auto world = test::ring_corridor();
  f.map(world, {test::ring_pose(0.0)}, 10);
  // The outer wall below the robot at (0, -8) is occupied, the corridor between it and the robot free,
  // and the far side of the inner block never seen.
  const Eigen::Vector2i wall = f.grid.cell_of({0.5, -8.0 - 0.01});
  const Eigen::Vector2i corridor = f.grid.cell_of({0.5, -7.3});
  const Eigen::Vector2i hidden = f.grid.cell_of({0.0, 0.0});
  EXPECT_GT(f.grid.probability(wall.x(), wall.y()), 0.75F);
  EXPECT_LT(f.grid.probability(corridor.x(), corridor.y()), 0.45F);  // ten misses: 0.49 -> 0.40
  EXPECT_EQ(f.grid.cell(hidden.x(), hidden.y()), kUnknownCell);
  EXPECT_FALSE(f.grid.known_box().empty());
}

TEST(ProbabilityGrid, OneScanUpdatesACellOnce) {
  // Many rays cross the cells next to the sensor; each scan may move a cell's odds once only.
  GridFixture f;
  const auto world = test::ring_corridor();
  f.map(world, {test::ring_pose(0.0)}, 1);
  const Eigen::Vector2i next_to_sensor = f.grid.cell_of(test::ring_pose(0.0).translation() + Eigen::Vector2d(0.06, 0.0));
  EXPECT_NEAR(f.grid.probability(next_to_sensor.x(), next_to_sensor.y()), 0.49F, 1e-3F);
}

TEST(ProbabilityGrid, CropKeepsTheObservedCellsAndTheirPlace) {
  GridFixture f;
  const auto world = test::ring_corridor();
  f.map(world, {test::ring_pose(0.0)}, 3);
  std::vector<std::uint16_t> small(f.grid.limits().cell_count());
  ProbabilityGrid cropped;
  ASSERT_TRUE(f.grid.crop_into(small, cropped));
  EXPECT_LT(cropped.limits().cell_count(), f.grid.limits().cell_count());
  const Eigen::Vector2d wall(0.5, -8.01);
  const Eigen::Vector2i a = f.grid.cell_of(wall);
  const Eigen::Vector2i b = cropped.cell_of(wall);
  EXPECT_EQ(f.grid.cell(a.x(), a.y()), cropped.cell(b.x(), b.y()));
  std::vector<std::uint16_t> tiny(4);
  EXPECT_FALSE(f.grid.crop_into(tiny, cropped));
}

TEST(GridRefiner, RecoversAnOffsetOfAFewCells) {
  GridFixture f;
  const auto world = test::ring_corridor();
  const Pose2d truth = test::ring_pose(4.0);
  f.map(world, {test::ring_pose(0.0), test::ring_pose(2.0), test::ring_pose(4.0), test::ring_pose(6.0)});
  const auto points = scan_points_from(world, truth);
  const Pose2d start{truth.x_m + 0.12, truth.y_m - 0.08, truth.yaw_rad + 0.03};
  GridRefinerConfig config;
  config.translation_weight = 0.0;  // no pull towards the wrong start
  config.rotation_weight = 0.0;
  const GridRefinement r = refine_against_grid(f.grid, points, start, start, config);
  EXPECT_NEAR(r.T_grid_scan.x_m, truth.x_m, 0.02);
  EXPECT_NEAR(r.T_grid_scan.y_m, truth.y_m, 0.02);
  EXPECT_NEAR(r.T_grid_scan.yaw_rad, truth.yaw_rad, 0.004);
  EXPECT_GT(r.mean_probability, 0.6);
  // Along the corridor the match is weakest: its variance is the largest of the two translations.
  EXPECT_GT(r.covariance(0, 0), r.covariance(1, 1));
}

TEST(CorrelativeMatcher, RecoversATurnTooLargeForTheGradient) {
  GridFixture f;
  const auto world = test::ring_corridor();
  const Pose2d truth = test::ring_pose(4.0);
  f.map(world, {test::ring_pose(0.0), test::ring_pose(2.0), test::ring_pose(4.0), test::ring_pose(6.0)});
  const auto points = scan_points_from(world, truth);
  const Pose2d predicted{truth.x_m + 0.06, truth.y_m - 0.04, truth.yaw_rad + 0.2};  // 11.5 degrees off
  const CorrelativeMatch m = match_correlative(f.grid, points, predicted, CorrelativeMatcherConfig{});
  EXPECT_NEAR(m.T_grid_scan.x_m, truth.x_m, 0.051);
  EXPECT_NEAR(m.T_grid_scan.y_m, truth.y_m, 0.051);
  EXPECT_NEAR(m.T_grid_scan.yaw_rad, truth.yaw_rad, 0.01);  // two angular steps: the penalty leans towards the prediction
  GridRefinerConfig no_prior;
  no_prior.translation_weight = no_prior.rotation_weight = 0.0;
  const GridRefinement refined = refine_against_grid(f.grid, points, m.T_grid_scan, m.T_grid_scan, no_prior);
  EXPECT_NEAR(refined.T_grid_scan.yaw_rad, truth.yaw_rad, 0.003);
  // A window of zero leaves the prediction alone.
  CorrelativeMatcherConfig off;
  off.linear_window_m = 0.0;
  EXPECT_EQ(match_correlative(f.grid, points, predicted, off).T_grid_scan.yaw_rad, predicted.yaw_rad);
}

TEST(GridRefiner, TheCostGradientMatchesFiniteDifferences) {
  GridFixture f;
  const auto world = test::ring_corridor();
  f.map(world, {test::ring_pose(0.0)});
  const Eigen::Vector2d p(0.53, -7.93);
  Eigen::Vector2d g;
  (void)correspondence_cost(f.grid, p, &g);
  const double h = 1e-5;
  const double gx = (correspondence_cost(f.grid, p + Eigen::Vector2d(h, 0), nullptr) -
                     correspondence_cost(f.grid, p - Eigen::Vector2d(h, 0), nullptr)) / (2 * h);
  const double gy = (correspondence_cost(f.grid, p + Eigen::Vector2d(0, h), nullptr) -
                     correspondence_cost(f.grid, p - Eigen::Vector2d(0, h), nullptr)) / (2 * h);
  EXPECT_NEAR(g.x(), gx, 1e-4 * (1 + std::abs(gx)));
  EXPECT_NEAR(g.y(), gy, 1e-4 * (1 + std::abs(gy)));
}

TEST(PrecomputationStack, EachLevelBoundsTheFinerOnes) {
  GridFixture f(400);
  const auto world = test::ring_corridor();
  f.map(world, {Pose2d{0.0, -6.5, 0.0}}, 3);
  PrecomputationStack stack;
  stack.reserve(400 * 400, 400, 400, 5);
  ASSERT_TRUE(stack.build(f.grid));
  for (int h = 1; h < 5; ++h) {
    const int w = 1 << h;
    for (int y = -w; y < 400; y += 7) {
      for (int x = -w; x < 400; x += 5) {
        std::uint8_t expected = 0;
        for (int dy = 0; dy < w; ++dy) {
          for (int dx = 0; dx < w; ++dx) expected = std::max(expected, stack.value(0, x + dx, y + dy));
        }
        ASSERT_EQ(stack.value(h, x, y), expected) << "level " << h << " at " << x << "," << y;
      }
    }
  }
}

TEST(BranchAndBoundMatcher, FindsAMatchMetresAndDegreesAway) {
  GridFixture f;
  const auto world = test::ring_corridor();
  const Pose2d truth = test::ring_pose(3.0);
  f.map(world, {test::ring_pose(0.0), test::ring_pose(2.0), test::ring_pose(4.0), test::ring_pose(6.0)});
  std::vector<std::uint16_t> cropped_cells(f.grid.limits().cell_count());
  ProbabilityGrid cropped;
  ASSERT_TRUE(f.grid.crop_into(cropped_cells, cropped));
  PrecomputationStack stack;
  stack.reserve(cropped.limits().cell_count(), cropped.limits().width, cropped.limits().height, 7);
  ASSERT_TRUE(stack.build(cropped));
  BranchAndBoundMatcher matcher;
  ASSERT_TRUE(matcher.init(BranchAndBoundConfig{3.0, 0.35, 1024, 1024}, 7).ok());
  const auto points = scan_points_from(world, truth);
  const Pose2d start{truth.x_m - 1.3, truth.y_m + 0.6, truth.yaw_rad + 0.25};
  const BranchAndBoundMatch m = matcher.match(stack, points, start, 0.6F);
  ASSERT_TRUE(m.found);
  EXPECT_NEAR(m.T_grid_scan.x_m, truth.x_m, 0.06);
  EXPECT_NEAR(m.T_grid_scan.y_m, truth.y_m, 0.06);
  EXPECT_NEAR(m.T_grid_scan.yaw_rad, truth.yaw_rad, 0.01);
  EXPECT_GT(m.score, 0.7F);
  // The exhaustive search would score every angle x every translation; branch and bound far fewer.
  EXPECT_LT(m.candidates_scored, 2000000U);
  // Turned 90 degrees, beyond the angular window, the corridor's walls cannot line up.
  const auto turned = scan_points_from(world, Pose2d{truth.x_m, truth.y_m, truth.yaw_rad + 1.5708});
  EXPECT_FALSE(matcher.match(stack, turned, start, 0.6F).found);
}

TEST(ScanPoints, DropsNoReturnsAndCountsThem) {
  const std::vector<float> ranges = {1.0F, 30.0F, 0.05F, std::numeric_limits<float>::quiet_NaN(), 20.0F, 2.0F};
  LaserScanView v;
  v.angle_min_rad = 0.0F;
  v.angle_increment_rad = 0.5F;
  v.range_min_m = 0.1F;
  v.range_max_m = 30.0F;
  v.ranges_m = ranges;
  std::vector<Eigen::Vector2f> out;
  out.reserve(8);
  const ScanPointCounts c = scan_to_points(v, Pose2d{0.04, 0.0, 0.0}, 0.0F, 15.0F, out);
  EXPECT_EQ(c.valid, 2U);
  EXPECT_EQ(c.no_return, 2U);
  EXPECT_EQ(c.non_finite, 1U);
  EXPECT_EQ(c.out_of_range, 1U);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_NEAR(out[0].x(), 1.04F, 1e-6F);  // the mount's offset applies
}

TEST(ScanPoints, AdaptiveVoxelFilterKeepsAtLeastTheMinimum) {
  const auto world = test::ring_corridor();
  const auto points = scan_points_from(world, test::ring_pose(0.0));
  std::vector<Eigen::Vector2f> out, scratch;
  out.reserve(points.size());
  scratch.reserve(points.size());
  adaptive_voxel_filter(points, 150, 0.5F, out, scratch);
  EXPECT_GE(out.size(), 150U);
  EXPECT_LT(out.size(), points.size());
}

}  // namespace
}  // namespace strata::estimator::slam2d

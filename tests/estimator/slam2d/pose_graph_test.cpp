#include "strata/estimator/slam2d/pose_graph.hpp"

#include "pose_graph_scenario.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/core/random.hpp"
#include "strata/estimator/slam2d/relative_pose_error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace strata::estimator::slam2d {
namespace {

using scenario::PoseGraphScenario;
using scenario::SquareLapsSpec;

constexpr double kPi = 3.14159265358979323846;

struct PoseErrors {
  double max_position_m = 0.0;
  double max_yaw_rad = 0.0;
};

PoseErrors errors(const PoseGraph2d& graph, const std::vector<Pose2d>& truth) {
  PoseErrors out;
  for (int i = 0; i < graph.pose_count(); ++i) {
    const Pose2d& p = graph.pose(i);
    const Pose2d& t = truth[static_cast<std::size_t>(i)];
    out.max_position_m = std::max(out.max_position_m, std::hypot(p.x_m - t.x_m, p.y_m - t.y_m));
    out.max_yaw_rad = std::max(out.max_yaw_rad, std::abs(wrap_angle_rad(p.yaw_rad - t.yaw_rad)));
  }
  return out;
}

std::vector<Pose2d> poses_of(const PoseGraph2d& graph) {
  std::vector<Pose2d> out;
  for (int i = 0; i < graph.pose_count(); ++i) out.push_back(graph.pose(i));
  return out;
}

PoseGraphConfig tight_config() {
  PoseGraphConfig config;
  config.max_iterations = 50;
  config.function_tolerance = 1e-14;
  config.parameter_tolerance = 1e-12;
  config.gradient_tolerance = 1e-12;
  return config;
}

void init_or_fail(PoseGraph2d& graph, int max_poses, int max_constraints, const PoseGraphConfig& config) {
  const core::InitStatus status = graph.init(max_poses, max_constraints, config);
  ASSERT_TRUE(status.ok()) << status.error().message;
}

TEST(RelativePoseError, JacobiansMatchCentralDifferences) {
  core::Rng rng(11);
  constexpr double kStep = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    // Every fourth case puts the angles near +-pi, where the wrap must not disturb the derivative.
    const double yaw_scale = trial % 4 == 0 ? 0.0 : 1.0;
    const Pose2d from{rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0),
                      yaw_scale * rng.uniform(-kPi, kPi) + (1.0 - yaw_scale) * (kPi - 1e-3)};
    const Pose2d to{rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0),
                    yaw_scale * rng.uniform(-kPi, kPi) - (1.0 - yaw_scale) * (kPi - 1e-3)};
    const Pose2d measured{rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-kPi, kPi)};
    const RelativePoseError2d analytic = relative_pose_error(from, to, measured);
    Eigen::Matrix3d numeric_from;
    Eigen::Matrix3d numeric_to;
    for (int k = 0; k < 3; ++k) {
      const auto perturbed = [&](Pose2d p, double d) {
        (k == 0 ? p.x_m : k == 1 ? p.y_m : p.yaw_rad) += d;
        return p;
      };
      const auto difference = [](const Eigen::Vector3d& plus, const Eigen::Vector3d& minus) {
        Eigen::Vector3d d = plus - minus;
        d.z() = wrap_angle_rad(d.z());
        return Eigen::Vector3d(d / (2.0 * kStep));
      };
      numeric_from.col(k) = difference(relative_pose_error(perturbed(from, kStep), to, measured).error,
                                       relative_pose_error(perturbed(from, -kStep), to, measured).error);
      numeric_to.col(k) = difference(relative_pose_error(from, perturbed(to, kStep), measured).error,
                                     relative_pose_error(from, perturbed(to, -kStep), measured).error);
    }
    EXPECT_LT((analytic.d_error_d_from - numeric_from).cwiseAbs().maxCoeff(), 1e-7) << "case " << trial;
    EXPECT_LT((analytic.d_error_d_to - numeric_to).cwiseAbs().maxCoeff(), 1e-7) << "case " << trial;
  }
}

TEST(RelativePoseError, IsZeroExactlyWhenTheMeasurementMatches) {
  const Pose2d from{1.0, -2.0, 3.0};
  const Pose2d to{-4.0, 0.5, -2.9};
  const RelativePoseError2d e = relative_pose_error(from, to, between(from, to));
  EXPECT_LT(e.error.cwiseAbs().maxCoeff(), 1e-12);
  // The translation error is in the `from` frame: moving `to` by 0.1 m along from's x axis gives (0.1, 0).
  const Pose2d moved{to.x_m + 0.1 * std::cos(3.0), to.y_m + 0.1 * std::sin(3.0), to.yaw_rad};
  const RelativePoseError2d e2 = relative_pose_error(from, moved, between(from, to));
  EXPECT_NEAR(e2.error.x(), 0.1, 1e-12);
  EXPECT_NEAR(e2.error.y(), 0.0, 1e-12);
  EXPECT_NEAR(e2.error.z(), 0.0, 1e-12);
}

TEST(PoseGraph2d, ExactMeasurementsPullADriftedSquareBackOntoTheTruth) {
  SquareLapsSpec spec;
  spec.laps = 2;
  spec.odometry_sigma_m = 0.05;  // drift of the start; the measurements themselves are made exact below
  spec.odometry_sigma_rad = 0.01;
  PoseGraphScenario s = scenario::square_laps(spec);
  for (PoseGraphConstraint2d& c : s.constraints) {
    c.T_from_to = between(s.truth[static_cast<std::size_t>(c.from)], s.truth[static_cast<std::size_t>(c.to)]);
  }
  PoseGraph2d graph;
  init_or_fail(graph, 200, 400, tight_config());
  ASSERT_TRUE(scenario::load(graph, s));
  const PoseErrors before = errors(graph, s.truth);
  EXPECT_GT(before.max_position_m, 0.5);  // odometry alone drifts far

  const PoseGraphSolveReport report = graph.optimize();
  EXPECT_TRUE(report.converged);
  EXPECT_TRUE(report.pattern_rebuilt);
  EXPECT_LT(report.final_cost, 1e-18);
  EXPECT_LT(report.final_cost, report.initial_cost);
  const PoseErrors after = errors(graph, s.truth);
  EXPECT_LT(after.max_position_m, 1e-9);
  EXPECT_LT(after.max_yaw_rad, 1e-10);
}

TEST(PoseGraph2d, NoisyOdometryWithLoopClosuresReachesTheSameOptimumFromAnyStart) {
  SquareLapsSpec spec;
  spec.laps = 3;
  const PoseGraphScenario s = scenario::square_laps(spec);
  PoseGraph2d from_odometry;
  init_or_fail(from_odometry, 300, 600, tight_config());
  ASSERT_TRUE(scenario::load(from_odometry, s));
  const PoseErrors drift = errors(from_odometry, s.truth);
  const PoseGraphSolveReport report = from_odometry.optimize();
  EXPECT_TRUE(report.converged);
  EXPECT_GT(report.accepted_steps, 1);
  const PoseErrors after = errors(from_odometry, s.truth);
  std::printf("square, 3 laps, %d poses, %d constraints: max error %.3f m %.4f rad from odometry, %.4f m %.5f rad "
              "optimized, %d iterations, cost %.1f -> %.3f\n",
              from_odometry.pose_count(), from_odometry.constraint_count(), drift.max_position_m, drift.max_yaw_rad,
              after.max_position_m, after.max_yaw_rad, report.iterations, report.initial_cost, report.final_cost);
  EXPECT_GT(drift.max_position_m, 0.1);
  // The first lap is held only by the odometry of the three laps and the closure at its end, so its
  // middle keeps part of the random walk (a few centimetres): the tight checks are the two below.
  EXPECT_LT(after.max_position_m, 0.08);
  EXPECT_LT(after.max_position_m, 0.5 * drift.max_position_m);
  EXPECT_LT(after.max_yaw_rad, 0.005);
  // At the optimum of a consistent graph, 2 * cost is chi-square with 3 * (constraints - free poses)
  // degrees of freedom (a little less, as Huber flattens the loop closures' tails).
  const double dof = 3.0 * (from_odometry.constraint_count() - (from_odometry.pose_count() - 1));
  EXPECT_NEAR(2.0 * report.final_cost, dof, 4.0 * std::sqrt(2.0 * dof));

  // The optimum does not depend on the start: from the truth it lands on the same poses.
  PoseGraph2d from_truth;
  init_or_fail(from_truth, 300, 600, tight_config());
  ASSERT_TRUE(scenario::load(from_truth, s));
  for (int i = 0; i < from_truth.pose_count(); ++i) ASSERT_TRUE(from_truth.set_pose(i, s.truth[static_cast<std::size_t>(i)]));
  EXPECT_TRUE(from_truth.optimize().converged);
  const PoseErrors apart = errors(from_truth, poses_of(from_odometry));
  EXPECT_LT(apart.max_position_m, 1e-7);
  EXPECT_LT(apart.max_yaw_rad, 1e-8);
}

TEST(PoseGraph2d, HuberKeepsAWrongLoopClosureFromBendingTheMap) {
  SquareLapsSpec spec;
  spec.laps = 3;
  const PoseGraphScenario s = scenario::square_laps(spec);
  const std::vector<Pose2d> truth = s.truth;
  // The optimum with only the right loop closures, to compare against.
  PoseGraph2d clean;
  init_or_fail(clean, 300, 600, tight_config());
  ASSERT_TRUE(scenario::load(clean, s));
  ASSERT_TRUE(clean.optimize().converged);
  const std::vector<Pose2d> clean_poses = poses_of(clean);

  // A false match: pose 130 (second lap) claimed to be 3 m beside pose 25 and turned by 0.5 rad.
  PoseGraphConstraint2d wrong;
  wrong.from = 25;
  wrong.to = 130;
  wrong.T_from_to = between(truth[25], truth[130]) * Pose2d{3.0, -1.0, 0.5};
  wrong.sqrt_information = scenario::diagonal_sqrt_information(spec.loop_sigma_m, spec.loop_sigma_rad);
  const auto solve_with = [&](bool robust, PoseGraph2d& graph) {
    init_or_fail(graph, 300, 600, tight_config());
    ASSERT_TRUE(scenario::load(graph, s));
    wrong.robust = robust;
    ASSERT_TRUE(graph.add_constraint(wrong));
    const PoseGraphSolveReport report = graph.optimize();
    EXPECT_TRUE(report.converged);
    if (robust) {
      EXPECT_GE(report.downweighted_constraints, 1);
    }
  };
  PoseGraph2d robust;
  solve_with(true, robust);
  PoseGraph2d plain;
  solve_with(false, plain);
  const PoseErrors robust_shift = errors(robust, clean_poses);
  const PoseErrors plain_shift = errors(plain, clean_poses);
  std::printf("wrong loop closure: map moved %.4f m %.5f rad with Huber, %.3f m %.4f rad without; its weight %.4f\n",
              robust_shift.max_position_m, robust_shift.max_yaw_rad, plain_shift.max_position_m,
              plain_shift.max_yaw_rad, robust.constraint_weight(robust.constraint_count() - 1));
  // Huber bounds the outlier's pull to about one sigma of a loop closure; least squares lets it win.
  EXPECT_LT(robust_shift.max_position_m, 0.03);
  EXPECT_LT(errors(robust, truth).max_position_m, errors(clean, truth).max_position_m + 0.03);
  EXPECT_GT(plain_shift.max_position_m, 1.0);
  EXPECT_LT(robust.constraint_weight(robust.constraint_count() - 1), 0.01);
  EXPECT_EQ(plain.constraint_weight(plain.constraint_count() - 1), 1.0);  // not robust: never down-weighted
}

TEST(PoseGraph2d, TheEliminationOrderKeepsTheFactorSparse) {
  // Five laps whose loop closures all reach back to the first: eliminated in pose order, the first
  // lap's poses fill in with every later lap (about 350 entries of L per pose here); AMD on the block
  // graph keeps it to a few dozen.
  SquareLapsSpec spec;
  spec.laps = 5;
  spec.poses_per_side = 50;
  PoseGraph2d graph;
  init_or_fail(graph, 1100, 1200, PoseGraphConfig{});
  ASSERT_TRUE(scenario::load(graph, scenario::square_laps(spec)));
  const PoseGraphSolveReport report = graph.optimize();
  EXPECT_TRUE(report.converged);
  const double per_pose = static_cast<double>(report.factor_nonzeros) / (graph.pose_count() - 1);
  std::printf("%d poses, %d constraints: %lld entries in L, %.1f per free pose\n", graph.pose_count(),
              graph.constraint_count(), static_cast<long long>(report.factor_nonzeros), per_pose);
  EXPECT_LT(per_pose, 60.0);
}

TEST(PoseGraph2d, HuberMinimumOfTwoConflictingConstraintsIsExact) {
  // Pose 1 is told x = 0 (plain) and x = 10 (robust, scale 1): 0.5 * (x^2 + 2 |x - 10| - 1) is least at
  // x = 1, where the robust residual of 9 gets the weight 1/9; least squares would give x = 5.
  PoseGraph2d graph;
  init_or_fail(graph, 2, 2, tight_config());
  ASSERT_EQ(graph.add_pose(Pose2d{}), 0);
  ASSERT_EQ(graph.add_pose(Pose2d{4.0, 0.3, 0.2}), 1);
  PoseGraphConstraint2d near;
  near.from = 0;
  near.to = 1;
  ASSERT_TRUE(graph.add_constraint(near));
  PoseGraphConstraint2d far = near;
  far.T_from_to = Pose2d{10.0, 0.0, 0.0};
  far.robust = true;
  ASSERT_TRUE(graph.add_constraint(far));
  const PoseGraphSolveReport report = graph.optimize();
  EXPECT_TRUE(report.converged);
  // IRLS converges linearly on the robust term, so to 1e-7 rather than to rounding.
  EXPECT_NEAR(graph.pose(1).x_m, 1.0, 1e-7);
  EXPECT_NEAR(graph.pose(1).y_m, 0.0, 1e-9);
  EXPECT_NEAR(graph.pose(1).yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(graph.constraint_weight(1), 1.0 / 9.0, 1e-8);
  EXPECT_EQ(graph.constraint_weight(0), 1.0);
  EXPECT_NEAR(report.final_cost, 9.0, 1e-9);
  EXPECT_EQ(report.downweighted_constraints, 1);
}

TEST(PoseGraph2d, FixedPosesStayExactlyWhereTheyAre) {
  SquareLapsSpec spec;
  const PoseGraphScenario s = scenario::square_laps(spec);
  PoseGraph2d graph;
  init_or_fail(graph, 200, 400, tight_config());
  ASSERT_TRUE(scenario::load(graph, s));
  EXPECT_TRUE(graph.fixed(0));  // the gauge, by default
  EXPECT_FALSE(graph.fixed(1));
  const Pose2d start0 = graph.pose(0);
  const Pose2d start40 = graph.pose(40);
  ASSERT_TRUE(graph.set_fixed(40, true));
  const PoseGraphSolveReport report = graph.optimize();
  EXPECT_TRUE(report.converged);
  EXPECT_EQ(std::memcmp(&graph.pose(0), &start0, sizeof(Pose2d)), 0);
  EXPECT_EQ(std::memcmp(&graph.pose(40), &start40, sizeof(Pose2d)), 0);
  EXPECT_GT(std::hypot(graph.pose(39).x_m - s.dead_reckoned[39].x_m, graph.pose(39).y_m - s.dead_reckoned[39].y_m),
            1e-4);  // its neighbours did move

  // Moving the gauge to another pose: the map is anchored there instead, and refixing changes the pattern.
  PoseGraph2d anchored;
  init_or_fail(anchored, 200, 400, tight_config());
  ASSERT_TRUE(scenario::load(anchored, s));
  ASSERT_TRUE(anchored.set_fixed(0, false));
  ASSERT_TRUE(anchored.set_pose(60, s.truth[60]));
  ASSERT_TRUE(anchored.set_fixed(60, true));
  EXPECT_TRUE(anchored.optimize().converged);
  EXPECT_EQ(std::memcmp(&anchored.pose(60), &s.truth[60], sizeof(Pose2d)), 0);
  EXPECT_LT(errors(anchored, s.truth).max_position_m, 0.1);
  ASSERT_TRUE(anchored.set_fixed(0, true));
  EXPECT_TRUE(anchored.optimize().pattern_rebuilt);
  EXPECT_FALSE(anchored.optimize().pattern_rebuilt);
}

TEST(PoseGraph2d, FullGraphRefusesAndCounts) {
  PoseGraph2d graph;
  init_or_fail(graph, 3, 2, PoseGraphConfig{});
  EXPECT_EQ(graph.add_pose(Pose2d{}), 0);
  EXPECT_EQ(graph.add_pose(Pose2d{1.0, 0.0, 0.0}), 1);
  EXPECT_EQ(graph.add_pose(Pose2d{2.0, 0.0, 0.0}), 2);
  EXPECT_EQ(graph.add_pose(Pose2d{3.0, 0.0, 0.0}), -1);
  EXPECT_EQ(graph.add_pose(Pose2d{3.0, 0.0, 0.0}), -1);
  EXPECT_EQ(graph.pose_count(), 3);
  EXPECT_EQ(graph.counters().poses_rejected_full, 2u);
  PoseGraphConstraint2d c;
  c.from = 0;
  c.to = 1;
  c.T_from_to = Pose2d{1.0, 0.0, 0.0};
  EXPECT_TRUE(graph.add_constraint(c));
  c.from = 1;
  c.to = 2;
  EXPECT_TRUE(graph.add_constraint(c));
  EXPECT_FALSE(graph.add_constraint(c));
  EXPECT_EQ(graph.constraint_count(), 2);
  EXPECT_EQ(graph.counters().constraints_rejected_full, 1u);
  EXPECT_EQ(graph.counters().constraints_rejected_bad_index, 0u);
  // What was accepted still solves.
  EXPECT_TRUE(graph.optimize().converged);
  EXPECT_NEAR(graph.pose(2).x_m, 2.0, 1e-9);
}

TEST(PoseGraph2d, BadIndicesAreRefusedAndCounted) {
  PoseGraph2d graph;
  init_or_fail(graph, 10, 10, PoseGraphConfig{});
  ASSERT_EQ(graph.add_pose(Pose2d{}), 0);
  ASSERT_EQ(graph.add_pose(Pose2d{}), 1);
  const int pairs[][2] = {{-1, 0}, {0, 2}, {2, 0}, {1, 1}, {0, -5}, {7, 8}};
  for (const auto& pair : pairs) {
    PoseGraphConstraint2d c;
    c.from = pair[0];
    c.to = pair[1];
    EXPECT_FALSE(graph.add_constraint(c)) << pair[0] << " -> " << pair[1];
  }
  EXPECT_EQ(graph.counters().constraints_rejected_bad_index, 6u);
  EXPECT_EQ(graph.constraint_count(), 0);
  EXPECT_FALSE(graph.set_pose(2, Pose2d{}));
  EXPECT_FALSE(graph.set_pose(-1, Pose2d{}));
  EXPECT_FALSE(graph.set_fixed(5, true));
  EXPECT_EQ(graph.counters().bad_pose_calls, 3u);
}

TEST(PoseGraph2d, NonFiniteInputIsRefusedAndCounted) {
  PoseGraph2d graph;
  init_or_fail(graph, 10, 10, PoseGraphConfig{});
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(graph.add_pose(Pose2d{kNan, 0.0, 0.0}), -1);
  EXPECT_EQ(graph.add_pose(Pose2d{0.0, 0.0, kInf}), -1);
  EXPECT_EQ(graph.counters().poses_rejected_non_finite, 2u);
  ASSERT_EQ(graph.add_pose(Pose2d{}), 0);
  ASSERT_EQ(graph.add_pose(Pose2d{1.0, 0.0, 0.0}), 1);
  PoseGraphConstraint2d good;
  good.from = 0;
  good.to = 1;
  good.T_from_to = Pose2d{1.0, 0.0, 0.0};
  PoseGraphConstraint2d bad_pose = good;
  bad_pose.T_from_to.yaw_rad = kNan;
  PoseGraphConstraint2d bad_information = good;
  bad_information.sqrt_information(0, 2) = kNan;
  PoseGraphConstraint2d infinite_information = good;
  infinite_information.sqrt_information(1, 1) = -kInf;
  EXPECT_FALSE(graph.add_constraint(bad_pose));
  EXPECT_FALSE(graph.add_constraint(bad_information));
  EXPECT_FALSE(graph.add_constraint(infinite_information));
  EXPECT_EQ(graph.counters().constraints_rejected_non_finite, 3u);
  EXPECT_EQ(graph.constraint_count(), 0);
  EXPECT_FALSE(graph.set_pose(1, Pose2d{0.0, kNan, 0.0}));
  EXPECT_EQ(graph.counters().bad_pose_calls, 1u);
  EXPECT_TRUE(graph.add_constraint(good));
  EXPECT_TRUE(graph.optimize().converged);
  EXPECT_TRUE(std::isfinite(graph.pose(1).x_m));
}

TEST(PoseGraph2d, TwoRunsAreBitIdentical) {
  SquareLapsSpec spec;
  spec.laps = 3;
  const PoseGraphScenario s = scenario::square_laps(spec);
  PoseGraph2d a;
  PoseGraph2d b;
  init_or_fail(a, 300, 600, PoseGraphConfig{});
  init_or_fail(b, 300, 600, PoseGraphConfig{});
  ASSERT_TRUE(scenario::load(a, s));
  ASSERT_TRUE(scenario::load(b, s));
  const PoseGraphSolveReport ra = a.optimize();
  const PoseGraphSolveReport rb = b.optimize();
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(std::memcmp(&ra.final_cost, &rb.final_cost, sizeof(double)), 0);
  for (int i = 0; i < a.pose_count(); ++i) {
    ASSERT_EQ(std::memcmp(&a.pose(i), &b.pose(i), sizeof(Pose2d)), 0) << "pose " << i;
  }
}

TEST(PoseGraph2d, AddingAllocatesNothingAndReoptimizingOnlyInTheFactorization) {
  SquareLapsSpec spec;
  spec.laps = 3;
  const PoseGraphScenario s = scenario::square_laps(spec);
  PoseGraph2d graph;
  init_or_fail(graph, 300, 600, PoseGraphConfig{});
  {
    core::ScopedAllocationFreeze freeze;
    ASSERT_TRUE(scenario::load(graph, s));
    EXPECT_EQ(freeze.allocations(), 0u);
  }
  EXPECT_TRUE(graph.optimize().pattern_rebuilt);
  // Moved back to the odometry start, the same pattern is solved again without new analysis.
  for (int i = 0; i < graph.pose_count(); ++i) ASSERT_TRUE(graph.set_pose(i, s.dead_reckoned[static_cast<std::size_t>(i)]));
  PoseGraphSolveReport report;
  std::uint64_t allocations = 0;
  {
    core::ScopedAllocationFreeze freeze;
    report = graph.optimize();
    allocations = freeze.allocations();
  }
  std::printf("re-optimizing %d poses: %d iterations, %llu allocations\n", graph.pose_count(), report.iterations,
              static_cast<unsigned long long>(allocations));
  EXPECT_FALSE(report.pattern_rebuilt);
  EXPECT_TRUE(report.converged);
  EXPECT_GT(report.iterations, 1);
  // Eigen's factorize() allocates one small index array per call; nothing per constraint or pose.
  EXPECT_LE(allocations, static_cast<std::uint64_t>(report.iterations));
}

TEST(PoseGraph2d, NothingToMoveIsConvergedAtOnce) {
  PoseGraph2d graph;
  init_or_fail(graph, 4, 4, PoseGraphConfig{});
  PoseGraphSolveReport empty = graph.optimize();
  EXPECT_TRUE(empty.converged);
  EXPECT_EQ(empty.iterations, 0);
  ASSERT_EQ(graph.add_pose(Pose2d{}), 0);
  ASSERT_EQ(graph.add_pose(Pose2d{2.0, 0.0, 0.0}), 1);
  ASSERT_TRUE(graph.set_fixed(1, true));
  PoseGraphConstraint2d c;
  c.from = 0;
  c.to = 1;
  c.T_from_to = Pose2d{1.0, 0.0, 0.0};
  ASSERT_TRUE(graph.add_constraint(c));
  const PoseGraphSolveReport all_fixed = graph.optimize();
  EXPECT_TRUE(all_fixed.converged);
  EXPECT_EQ(all_fixed.iterations, 0);
  EXPECT_NEAR(all_fixed.final_cost, 0.5, 1e-12);  // 1 m off with unit information
  EXPECT_EQ(graph.pose(1).x_m, 2.0);
}

TEST(PoseGraph2d, InitRefusesBadSizesAndSettingsWithAMessage) {
  PoseGraph2d graph;
  const auto message = [&](int poses, int constraints, const PoseGraphConfig& config) {
    const core::InitStatus status = graph.init(poses, constraints, config);
    EXPECT_FALSE(status.ok());
    if (status.ok()) return std::string();
    EXPECT_EQ(status.error().code, core::ErrorCode::config_error);
    return status.error().message;
  };
  EXPECT_EQ(message(0, 10, PoseGraphConfig{}), "slam2d pose graph: max_poses must be positive (got 0)");
  EXPECT_NE(message(10, -1, PoseGraphConfig{}).find("max_constraints"), std::string::npos);
  EXPECT_NE(message(200000000, 200000000, PoseGraphConfig{}).find("32-bit"), std::string::npos);
  PoseGraphConfig config;
  config.huber_scale = 0.0;
  EXPECT_NE(message(10, 10, config).find("huber_scale"), std::string::npos);
  config = PoseGraphConfig{};
  config.max_iterations = 0;
  EXPECT_NE(message(10, 10, config).find("max_iterations"), std::string::npos);
  config = PoseGraphConfig{};
  config.initial_lambda = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(10, 10, config).find("lambda"), std::string::npos);
  config = PoseGraphConfig{};
  config.gradient_tolerance = -1.0;
  EXPECT_NE(message(10, 10, config).find("tolerances"), std::string::npos);

  // A second init starts an empty graph.
  init_or_fail(graph, 2, 1, PoseGraphConfig{});
  ASSERT_EQ(graph.add_pose(Pose2d{}), 0);
  init_or_fail(graph, 2, 1, PoseGraphConfig{});
  EXPECT_EQ(graph.pose_count(), 0);
  EXPECT_EQ(graph.add_pose(Pose2d{}), 0);
  EXPECT_TRUE(graph.fixed(0));
}

}  // namespace
}  // namespace strata::estimator::slam2d

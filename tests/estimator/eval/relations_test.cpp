#include "strata/estimator/eval/relations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace strata::estimator::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

Quat yaw_quat(double yaw_rad) { return Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ())); }

StampedPose planar(core::Timestamp t, double x, double y, double yaw) {
  return StampedPose{t, Vec3(x, y, 0.0), yaw_quat(yaw)};
}

double yaw_of(const Quat& q) { return euler_zyx_from_quat(q).z(); }

// The README's unit-test vectors (../shared/data/freiburg2d/README.md): the raw odometry's motion
// inv(P1) P2 between the stamps of the first two relations of each file, and the error it leaves.
struct Vector {
  const char* relation_line;  // verbatim from the .relations file
  double dx, dy, dyaw;        // inv(P1) P2
  double ex, ey, eyaw;        // (x, y, yaw) of the error
  double e_t_m, e_r_deg;
};
const Vector kReadmeVectors[] = {
    {"90.239599 90.719599 0.422330 -0.000750 0.000000 0.000000 0.000000 0.017260", 0.380768, 0.000915, -0.006594,
     -0.041424, 0.011738, -0.023854, 0.043055, 1.3667},
    {"90.719599 91.321399 0.213430 -0.014750 0.000000 0.000000 0.000000 -0.405780", 0.143001, -0.010775, -0.408190,
     -0.070393, 0.004489, -0.002410, 0.070536, 0.1381},
    {"1216.630413 1217.490267 0.407950 -0.016330 0.000000 0.000000 0.000000 -0.069620", 0.464671, -0.015477, -0.076728,
     0.056848, 0.003752, -0.007108, 0.056971, 0.4072},
    {"1217.490267 1218.340166 0.461150 0.029270 0.000000 0.000000 0.000000 -0.001960", 0.405316, -0.000446, 0.014837,
     -0.055277, -0.037457, 0.016797, 0.066773, 0.9624},
};

TEST(Relations, ReadmeUnitTestVectorsGiveTheListedErrors) {
  for (const Vector& v : kReadmeVectors) {
    SCOPED_TRACE(v.relation_line);
    const auto relations = parse_relations(v.relation_line, "vector.relations");
    ASSERT_TRUE(relations.ok()) << relations.error().message;
    const Relation& r = relations.value().front();
    // P1 anywhere: the metric only sees inv(P1) P2.
    const StampedPose p1 = planar(r.t1, 12.5, -3.25, 2.8);
    StampedPose p2 = p1;
    p2.time = r.t2;
    p2.p_world_body_m = p1.p_world_body_m + p1.q_world_body * Vec3(v.dx, v.dy, 0.0);
    p2.q_world_body = p1.q_world_body * yaw_quat(v.dyaw);
    const auto metric = compute_relations_metric(Trajectory{p1, p2}, relations.value());
    ASSERT_TRUE(metric.ok()) << metric.error().message;
    ASSERT_EQ(metric.value().used, 1u);
    const RelationError& e = metric.value().errors.front();
    // The vectors are printed with 6 decimals, inputs and outputs alike.
    EXPECT_NEAR(e.p_error_m.x(), v.ex, 3e-6);
    EXPECT_NEAR(e.p_error_m.y(), v.ey, 3e-6);
    EXPECT_NEAR(e.p_error_m.z(), 0.0, 1e-12);
    EXPECT_NEAR(yaw_of(e.q_error), v.eyaw, 3e-6);
    EXPECT_NEAR(e.translation_m, v.e_t_m, 3e-6);
    EXPECT_NEAR(e.rotation_rad * kDeg, v.e_r_deg, 2e-4);
    EXPECT_NEAR(metric.value().translation_m.mean, v.e_t_m, 3e-6);
    EXPECT_EQ(metric.value().translation_m.std, 0.0);  // one value
  }
}

// error = (inv(P1) P2) inv(Expected), not inv(Expected) (inv(P1) P2): with a quarter turn and 1 m
// forward the first leaves (1, -1) m and 90 deg, the second 0 m.
TEST(Relations, ErrorKeepsCartographersOrder) {
  const core::Timestamp t0 = core::Timestamp::from_ns(0);
  const core::Timestamp t1 = core::Timestamp::from_ns(1'000'000'000);
  const Trajectory est = {planar(t0, 0, 0, 0), planar(t1, 1, 0, kPi / 2)};
  const Relations relations = {Relation{t0, t1, Vec3(1, 0, 0), Quat::Identity()}};
  const auto metric = compute_relations_metric(est, relations);
  ASSERT_TRUE(metric.ok()) << metric.error().message;
  const RelationError& e = metric.value().errors.front();
  EXPECT_NEAR(e.p_error_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(e.p_error_m.y(), -1.0, 1e-12);
  EXPECT_NEAR(e.translation_m, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(metric.value().rotation_deg.mean, 90.0, 1e-9);
  EXPECT_NEAR(metric.value().rotation_squared_deg2.mean, 8100.0, 1e-6);
}

// Translation errors 0.1, 0.2, 0.3, 0.4 m: mean 0.25, sample std sqrt(0.05 / 3) = 0.129099...;
// squared 0.01, 0.04, 0.09, 0.16: mean 0.075, sample std sqrt(0.0129 / 3) = 0.0655744...
// Rotation errors 1, 2, 3, 4 deg (about x, y and z: the metric is 3D): mean 2.5, std 1.290994...;
// squared 1, 4, 9, 16: mean 7.5, sample std sqrt(129 / 3) = 6.557439...
TEST(Relations, MeanAndSampleStdOfTheFourSeries) {
  Trajectory est;
  Relations relations;
  const Vec3 axes[] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3(1, 1, 1).normalized()};
  for (int i = 0; i < 4; ++i) {
    const core::Timestamp a = core::Timestamp::from_ns(2'000'000'000LL * i);
    const core::Timestamp b = a + core::Duration::seconds(1);
    const Quat q_a = yaw_quat(0.3 * i);
    est.push_back(StampedPose{a, Vec3(i, 2.0 * i, 0.5), q_a});
    // Estimated motion: straight up 1 m and a turn of (i + 1) deg; reference: the same turn missing and
    // the translation short by 0.1 (i + 1) m, so the error is (0, 0, 0.1 (i + 1)) m and (i + 1) deg.
    const Quat turn(Eigen::AngleAxisd((i + 1) / kDeg, axes[i]));
    est.push_back(StampedPose{b, est.back().p_world_body_m + q_a * Vec3(0, 0, 1), q_a * turn});
    relations.push_back(Relation{a, b, turn.conjugate() * Vec3(0, 0, 1.0 - 0.1 * (i + 1)), Quat::Identity()});
  }
  const auto metric = compute_relations_metric(est, relations);
  ASSERT_TRUE(metric.ok()) << metric.error().message;
  const RelationsMetric& m = metric.value();
  EXPECT_EQ(m.used, 4u);
  EXPECT_EQ(m.skipped, 0u);
  EXPECT_NEAR(m.translation_m.mean, 0.25, 1e-12);
  EXPECT_NEAR(m.translation_m.std, std::sqrt(0.05 / 3.0), 1e-12);
  EXPECT_NEAR(m.translation_squared_m2.mean, 0.075, 1e-12);
  EXPECT_NEAR(m.translation_squared_m2.std, std::sqrt(0.0129 / 3.0), 1e-12);
  EXPECT_NEAR(m.rotation_deg.mean, 2.5, 1e-9);
  EXPECT_NEAR(m.rotation_deg.std, std::sqrt(5.0 / 3.0), 1e-9);
  EXPECT_NEAR(m.rotation_squared_deg2.mean, 7.5, 1e-8);
  EXPECT_NEAR(m.rotation_squared_deg2.std, std::sqrt(129.0 / 3.0), 1e-8);
}

TEST(Relations, StampsOutsideTheEstimateAreSkippedAndCounted) {
  const auto t = [](double s) { return core::Timestamp::from_seconds(s); };
  const Trajectory est = {planar(t(10), 0, 0, 0), planar(t(20), 10, 0, 0)};
  const Relations relations = {Relation{t(9.999), t(15), Vec3(5, 0, 0), Quat::Identity()},
                               Relation{t(10), t(20), Vec3(10, 0, 0), Quat::Identity()},
                               Relation{t(12), t(20.001), Vec3(8, 0, 0), Quat::Identity()}};
  const auto metric = compute_relations_metric(est, relations);
  ASSERT_TRUE(metric.ok()) << metric.error().message;
  EXPECT_EQ(metric.value().used, 1u);
  EXPECT_EQ(metric.value().skipped, 2u);
  EXPECT_EQ(metric.value().errors.front().relation, 1u);

  const auto none = compute_relations_metric(est, Relations{relations[0], relations[2]});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().message,
            "relations: none of the 2 relations lies inside the estimate's time span (10.000000000 to 20.000000000 s)");
}

TEST(Relations, PoseAtInterpolatesLinearlyAndAlongTheShorterArc) {
  const auto t = [](double s) { return core::Timestamp::from_seconds(s); };
  // From +170 deg to -170 deg is a 20 deg turn through 180 deg, not 340 deg back through 0.
  const Trajectory est = {planar(t(1), 0, 0, 170 / kDeg), planar(t(2), 2, 4, -170 / kDeg),
                          planar(t(3), 3, 4, 0)};
  const auto exact = pose_at(est, t(2));
  ASSERT_TRUE(exact.has_value());
  EXPECT_EQ(exact->p_world_body_m, Vec3(2, 4, 0));
  const auto quarter = pose_at(est, t(1.25));
  ASSERT_TRUE(quarter.has_value());
  EXPECT_NEAR((quarter->p_world_body_m - Vec3(0.5, 1.0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(yaw_of(quarter->q_world_body) * kDeg, 175.0, 1e-9);
  const auto mid = pose_at(est, t(1.5));
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(std::fabs(yaw_of(mid->q_world_body)) * kDeg, 180.0, 1e-9);
  EXPECT_FALSE(pose_at(est, t(0.999999999)).has_value());
  EXPECT_FALSE(pose_at(est, t(3.000000001)).has_value());
  EXPECT_TRUE(pose_at(est, t(3)).has_value());
  EXPECT_FALSE(pose_at(Trajectory{}, t(3)).has_value());
}

TEST(Relations, ParserReadsStampsExactlyAndSkipsComments) {
  const auto parsed = parse_relations(
      "# t1 t2 x y z roll pitch yaw\n\n90.239599 90.719599 0.42233 -0.00075 0 0 0 0.01726\r\n"
      "\t1.5\t2.25 1 2 3 0.1 -0.2 0.3\n",
      "a.relations");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  const Relations& r = parsed.value();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].t1.ns, 90'239'599'000LL);
  EXPECT_EQ(r[0].t2.ns, 90'719'599'000LL);
  EXPECT_EQ(r[0].p_1_2_m, Vec3(0.42233, -0.00075, 0));
  EXPECT_NEAR(yaw_of(r[0].q_1_2), 0.01726, 1e-15);
  // roll, pitch, yaw about x, y, z, composed yaw * pitch * roll.
  EXPECT_NEAR(euler_zyx_from_quat(r[1].q_1_2).x(), 0.1, 1e-12);
  EXPECT_NEAR(euler_zyx_from_quat(r[1].q_1_2).y(), -0.2, 1e-12);
  EXPECT_NEAR(euler_zyx_from_quat(r[1].q_1_2).z(), 0.3, 1e-12);
}

std::string parse_error(const std::string& text) {
  const auto parsed = parse_relations(text, "bad.relations");
  return parsed.ok() ? "accepted" : parsed.error().message;
}

TEST(Relations, ParserNamesFileLineAndProblem) {
  EXPECT_EQ(parse_error("# header\n1 2 0 0 0 0 0 0\n3 4 0.5 0 0\n"),
            "relations bad.relations: line 3: expected 8 numbers (t1 t2 x y z roll pitch yaw), found 5");
  EXPECT_EQ(parse_error("1 2 nan 0 0 0 0 0\n"), "relations bad.relations: line 1: x is not finite ('nan')");
  EXPECT_EQ(parse_error("1 2 0 0 0 0 0 1e999\n"), "relations bad.relations: line 1: yaw is not a number ('1e999')");
  EXPECT_EQ(parse_error("1 2x 0 0 0 0 0 0\n"), "relations bad.relations: line 1: t2 is not a number ('2x')");
  EXPECT_EQ(parse_error("5e9 6e9 0 0 0 0 0 0\n"),
            "relations bad.relations: line 1: t1 is out of range ('5e9', at most 4e9 s either way)");
  EXPECT_EQ(parse_error("1 2 0 0 0 0 0 0 0\n"),
            "relations bad.relations: line 1: expected 8 numbers (t1 t2 x y z roll pitch yaw), found 9");
  EXPECT_EQ(parse_error("# only a comment\n"), "relations bad.relations: no relations in the file");
  EXPECT_EQ(parse_error(""), "relations bad.relations: no relations in the file");
}

TEST(Relations, MissingFileIsAnError) {
  const auto r = read_relations("/nonexistent/x.relations");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("relations /nonexistent/x.relations: open failed", 0), 0u) << r.error().message;
}

}  // namespace
}  // namespace strata::estimator::eval

// The Freiburg benchmark logs themselves (../shared/data/freiburg2d, built only where it exists): the
// counts of its README, and its unit-test vectors computed from the raw odometry.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "strata/estimator/eval/relations.hpp"
#include "strata/estimator/slam2d/freiburg_log.hpp"

namespace strata::estimator::slam2d {
namespace {

const std::string kData = STRATA_FREIBURG2D_DIR;

TEST(FreiburgData, ScanLogsHaveTheReadmesCountsAndGeometry) {
  const struct {
    const char* file;
    std::size_t scans, beams;
    float increment_rad, range_max_m;
    double first_s, last_s;
  } cases[] = {{"aces.scans.txt", 7374, 180, 0.017550798F, 50.0F, 70.2899, 1435.809999},
               {"fr079.scans.txt", 4934, 360, 0.008750955F, 80.0F, 1211.520329, 2272.970282}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const auto log = FreiburgScanLog::read(kData + "/" + c.file);
    ASSERT_TRUE(log.ok()) << log.error().message;
    ASSERT_EQ(log.value().size(), c.scans);
    for (std::size_t i = 0; i < log.value().size(); ++i) {
      const LaserScanView s = log.value().scan(i);
      ASSERT_EQ(s.ranges_m.size(), c.beams) << "scan " << i;
      ASSERT_EQ(s.angle_increment_rad, c.increment_rad) << "scan " << i;
      ASSERT_EQ(s.range_max_m, c.range_max_m) << "scan " << i;
    }
    EXPECT_NEAR(log.value().scan(0).time_s, c.first_s, 1e-9);
    EXPECT_NEAR(log.value().scan(c.scans - 1).time_s, c.last_s, 1e-9);
  }
}

TEST(FreiburgData, OdometryLogsDropAcesRepeatedRow) {
  const auto aces = FreiburgOdometryLog::read(kData + "/aces.odom.txt");
  ASSERT_TRUE(aces.ok()) << aces.error().message;
  EXPECT_EQ(aces.value().records().size(), 7374u);
  EXPECT_EQ(aces.value().duplicates_dropped(), 1u);
  const auto fr079 = FreiburgOdometryLog::read(kData + "/fr079.odom.txt");
  ASSERT_TRUE(fr079.ok()) << fr079.error().message;
  EXPECT_EQ(fr079.value().records().size(), 8951u);
  EXPECT_EQ(fr079.value().duplicates_dropped(), 0u);
}

// README, "Unit-test vectors": inv(P1) P2 from the odometry between the first two relations' stamps.
TEST(FreiburgData, OdometryMotionsMatchTheReadmesUnitTestVectors) {
  const struct {
    const char* dataset;
    std::size_t relation;
    double dx, dy, dyaw, e_t_m, e_r_deg;
  } cases[] = {{"aces", 0, 0.380768, 0.000915, -0.006594, 0.043055, 1.3667},
               {"aces", 1, 0.143001, -0.010775, -0.408190, 0.070536, 0.1381},
               {"fr079", 0, 0.464671, -0.015477, -0.076728, 0.056971, 0.4072},
               {"fr079", 1, 0.405316, -0.000446, 0.014837, 0.066773, 0.9624}};
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.dataset) + " relation " + std::to_string(c.relation));
    const auto odometry = FreiburgOdometryLog::read(kData + "/" + c.dataset + ".odom.txt");
    ASSERT_TRUE(odometry.ok()) << odometry.error().message;
    const auto relations = eval::read_relations(kData + "/" + c.dataset + ".relations");
    ASSERT_TRUE(relations.ok()) << relations.error().message;
    const eval::Relation& r = relations.value()[c.relation];
    const auto p1 = odometry.value().odometry_at(r.t1);
    const auto p2 = odometry.value().odometry_at(r.t2);
    ASSERT_TRUE(p1.ok() && p2.ok());
    const Pose2d motion = between(p1.value(), p2.value());
    EXPECT_NEAR(motion.x_m, c.dx, 1e-6);
    EXPECT_NEAR(motion.y_m, c.dy, 1e-6);
    EXPECT_NEAR(motion.yaw_rad, c.dyaw, 1e-6);

    const auto to_pose = [](core::Timestamp t, const Pose2d& p) {
      return eval::StampedPose{t, Vec3(p.x_m, p.y_m, 0), Quat(Eigen::AngleAxisd(p.yaw_rad, Vec3::UnitZ()))};
    };
    const auto metric = eval::compute_relations_metric(
        eval::Trajectory{to_pose(r.t1, p1.value()), to_pose(r.t2, p2.value())}, eval::Relations{r});
    ASSERT_TRUE(metric.ok()) << metric.error().message;
    EXPECT_NEAR(metric.value().translation_m.mean, c.e_t_m, 1e-6);
    EXPECT_NEAR(metric.value().rotation_deg.mean, c.e_r_deg, 1e-4);
  }
}

}  // namespace
}  // namespace strata::estimator::slam2d

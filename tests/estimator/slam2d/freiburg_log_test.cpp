#include "strata/estimator/slam2d/freiburg_log.hpp"

#include <gtest/gtest.h>

#include <string>

namespace strata::estimator::slam2d {
namespace {

constexpr double kPi = 3.14159265358979323846;

core::Timestamp at(double seconds) { return core::Timestamp::from_seconds(seconds); }

const char* const kTwoScans =
    "# t angle_min angle_increment range_min range_max n ranges...\n"
    "70.289900 -1.5707964 0.017550798 0.300 50.000 3 46.560 47.310 50.000\n"
    "\n"
    "70.410399 -1.5707964 0.017550798 0.300 50.000 2 1.250 81.910\r\n";

TEST(FreiburgScanLog, ReadsScansIntoViewsOverOneRangeArray) {
  const auto log = FreiburgScanLog::parse(kTwoScans, "two.scans.txt");
  ASSERT_TRUE(log.ok()) << log.error().message;
  ASSERT_EQ(log.value().size(), 2u);
  EXPECT_EQ(log.value().time(0).ns, 70'289'900'000LL);
  EXPECT_EQ(log.value().time(1).ns, 70'410'399'000LL);
  const LaserScanView a = log.value().scan(0);
  EXPECT_DOUBLE_EQ(a.time_s, 70.2899);
  EXPECT_EQ(a.angle_min_rad, -1.5707964F);
  EXPECT_EQ(a.angle_increment_rad, 0.017550798F);
  EXPECT_EQ(a.range_min_m, 0.3F);
  EXPECT_EQ(a.range_max_m, 50.0F);
  ASSERT_EQ(a.ranges_m.size(), 3u);
  EXPECT_EQ(a.ranges_m[0], 46.56F);
  EXPECT_EQ(a.ranges_m[2], 50.0F);  // a no-return, kept for the consumer to discard
  const LaserScanView b = log.value().scan(1);
  ASSERT_EQ(b.ranges_m.size(), 2u);
  EXPECT_EQ(b.ranges_m[0], 1.25F);
  EXPECT_EQ(b.ranges_m[1], 81.91F);
  EXPECT_EQ(b.ranges_m.data(), a.ranges_m.data() + 3);
}

TEST(FreiburgScanLog, AngleIncrementCanBeOverridden) {
  FreiburgScanOptions options;
  options.angle_increment_rad = static_cast<float>(kPi / 180.0);  // the CARMEN notes' 1 deg
  const auto log = FreiburgScanLog::parse(kTwoScans, "two.scans.txt", options);
  ASSERT_TRUE(log.ok()) << log.error().message;
  EXPECT_EQ(log.value().scan(1).angle_increment_rad, static_cast<float>(kPi / 180.0));
}

std::string scan_error(const std::string& text) {
  const auto log = FreiburgScanLog::parse(text, "bad.scans.txt");
  return log.ok() ? "accepted" : log.error().message;
}

TEST(FreiburgScanLog, RejectsBadLinesNamingFileAndLine) {
  const std::string good = "1.0 -1.57 0.01 0.1 80 2 1.0 2.0\n";
  EXPECT_EQ(scan_error(good + "2.0 -1.57 0.01 0.1 80 2 1.0\n"),
            "scan log bad.scans.txt: line 2: n is 2 but the line has 1 ranges");
  EXPECT_EQ(scan_error(good + "2.0 -1.57 0.01 0.1 80 2 1.0 2.0 3.0\n"),
            "scan log bad.scans.txt: line 2: n is 2 but the line has 3 ranges");
  EXPECT_EQ(scan_error("1.0 -1.57 0.01 0.1 80\n"),
            "scan log bad.scans.txt: line 1: expected t angle_min angle_increment range_min range_max n and n "
            "ranges, found 5 fields");
  EXPECT_EQ(scan_error("1.0 -1.57 0.01 0.1 80 2.5 1 2\n"),
            "scan log bad.scans.txt: line 1: n must be a whole number of beams from 1 to 100000, got '2.5'");
  EXPECT_EQ(scan_error("1.0 -1.57 0.01 0.1 80 0 1\n"),
            "scan log bad.scans.txt: line 1: n must be a whole number of beams from 1 to 100000, got '0'");
  EXPECT_EQ(scan_error("1.0 -1.57 0.01 0.1 80 2 1.0 nan\n"),
            "scan log bad.scans.txt: line 1: range 1 is not finite ('nan')");
  EXPECT_EQ(scan_error("1.0 -1.57 0.01 0.1 80 2 -1.0 1.0\n"),
            "scan log bad.scans.txt: line 1: range 0 is negative ('-1.0')");
  EXPECT_EQ(scan_error("1.0 -1.57 inf 0.1 80 2 1.0 1.0\n"),
            "scan log bad.scans.txt: line 1: angle_increment is not finite ('inf')");
  EXPECT_EQ(scan_error("1.0 -1.57 0.01 0.1 1e39 2 1.0 1.0\n"),
            "scan log bad.scans.txt: line 1: range_max is out of range ('1e39')");
  EXPECT_EQ(scan_error("t -1.57 0.01 0.1 80 2 1.0 1.0\n"), "scan log bad.scans.txt: line 1: t is not a number ('t')");
  EXPECT_EQ(scan_error("1.0 -1.57 0.01 5 5 2 1.0 1.0\n"),
            "scan log bad.scans.txt: line 1: range_min must be >= 0 and range_max above it, got 5 and 5");
  EXPECT_EQ(scan_error(good + "# comment\n1.0 -1.57 0.01 0.1 80 2 1.0 2.0\n"),
            "scan log bad.scans.txt: line 3: t 1.0 is not after the previous scan's (1.000000000 on line 1)");
  EXPECT_EQ(scan_error("# header only\n"), "scan log bad.scans.txt: no scans in the file");
}

const char* const kOdometry =
    "# t x y theta vx wz\n"
    "10.0 0.0 0.0 3.0 0.0 0.0\n"
    "10.5 1.0 2.0 -3.0 0.5 0.1\n"
    "10.5 1.0 2.0 -3.0 0.5 0.1\n"  // an exact repeat, as ACES has at t = 1380.22 s
    "11.0 2.0 2.0 -1.0 0.5 0.1\n";

TEST(FreiburgOdometryLog, DropsExactRepeatsAndCountsThem) {
  const auto log = FreiburgOdometryLog::parse(kOdometry, "a.odom.txt");
  ASSERT_TRUE(log.ok()) << log.error().message;
  EXPECT_EQ(log.value().duplicates_dropped(), 1u);
  const auto& rows = log.value().records();
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].time.ns, 10'500'000'000LL);
  EXPECT_EQ(rows[1].T_odom_robot.x_m, 1.0);
  EXPECT_EQ(rows[1].T_odom_robot.yaw_rad, -3.0);
  EXPECT_EQ(rows[1].vx_mps, 0.5);
  EXPECT_EQ(rows[1].wz_radps, 0.1);
}

TEST(FreiburgOdometryLog, InterpolatesLinearlyAndAlongTheShorterArc) {
  const auto log = FreiburgOdometryLog::parse(kOdometry, "a.odom.txt");
  ASSERT_TRUE(log.ok()) << log.error().message;
  const auto exact = log.value().odometry_at(at(10.5));
  ASSERT_TRUE(exact.ok()) << exact.error().message;
  EXPECT_EQ(exact.value().x_m, 1.0);
  EXPECT_EQ(exact.value().yaw_rad, -3.0);
  // 3.0 to -3.0 rad turns 2 pi - 6 = 0.283 rad through pi, not 6 rad back through 0.
  const auto quarter = log.value().odometry_at(at(10.125));
  ASSERT_TRUE(quarter.ok()) << quarter.error().message;
  EXPECT_NEAR(quarter.value().x_m, 0.25, 1e-12);
  EXPECT_NEAR(quarter.value().y_m, 0.5, 1e-12);
  EXPECT_NEAR(quarter.value().yaw_rad, 3.0 + 0.25 * (2.0 * kPi - 6.0), 1e-12);
  const auto past_pi = log.value().odometry_at(at(10.375));
  ASSERT_TRUE(past_pi.ok()) << past_pi.error().message;
  EXPECT_NEAR(past_pi.value().yaw_rad, 3.0 + 0.75 * (2.0 * kPi - 6.0) - 2.0 * kPi, 1e-12);
  const auto later = log.value().odometry_at(at(10.75));
  ASSERT_TRUE(later.ok()) << later.error().message;
  EXPECT_NEAR(later.value().x_m, 1.5, 1e-12);
  EXPECT_NEAR(later.value().yaw_rad, -2.0, 1e-12);
  EXPECT_TRUE(log.value().odometry_at(at(11.0)).ok());

  const auto before = log.value().odometry_at(at(9.999));
  ASSERT_FALSE(before.ok());
  EXPECT_EQ(before.error().message,
            "odometry log a.odom.txt: time 9.999000000 s is outside the log (10.000000000 to 11.000000000 s)");
  EXPECT_FALSE(log.value().odometry_at(at(11.000000001)).ok());
}

std::string odometry_error(const std::string& text) {
  const auto log = FreiburgOdometryLog::parse(text, "bad.odom.txt");
  return log.ok() ? "accepted" : log.error().message;
}

TEST(FreiburgOdometryLog, RejectsBadLinesNamingFileAndLine) {
  const std::string good = "# t x y theta vx wz\n10.0 0 0 0 0 0\n";
  EXPECT_EQ(odometry_error(good + "9.5 1 0 0 0 0\n"),
            "odometry log bad.odom.txt: line 3: t 9.5 is before the time of line 2 (10.000000000)");
  EXPECT_EQ(odometry_error(good + "10.0 1 0 0 0 0\n"),
            "odometry log bad.odom.txt: line 3: t 10.0 repeats the time of line 2 (10.000000000) with different "
            "values");
  EXPECT_EQ(odometry_error(good + "11.0 1 0 0 0\n"),
            "odometry log bad.odom.txt: line 3: expected 6 numbers (t x y theta vx wz), found 5");
  EXPECT_EQ(odometry_error(good + "11.0 1 0 NaN 0 0\n"), "odometry log bad.odom.txt: line 3: theta is not finite ('NaN')");
  EXPECT_EQ(odometry_error(good + "11.0 1 0 0 0 0.1.2\n"),
            "odometry log bad.odom.txt: line 3: wz is not a number ('0.1.2')");
  EXPECT_EQ(odometry_error("abc 1 0 0 0 0\n"), "odometry log bad.odom.txt: line 1: t is not a number ('abc')");
  EXPECT_EQ(odometry_error("\n\n"), "odometry log bad.odom.txt: no rows in the file");
}

TEST(FreiburgLogs, MissingFilesAreErrors) {
  const auto scans = FreiburgScanLog::read("/nonexistent/a.scans.txt");
  ASSERT_FALSE(scans.ok());
  EXPECT_EQ(scans.error().message.rfind("scan log /nonexistent/a.scans.txt: open failed", 0), 0u);
  const auto odometry = FreiburgOdometryLog::read("/nonexistent");
  ASSERT_FALSE(odometry.ok());
  EXPECT_EQ(odometry.error().message.rfind("odometry log /nonexistent: open failed", 0), 0u);
}

}  // namespace
}  // namespace strata::estimator::slam2d

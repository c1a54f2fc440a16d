// The daemon's inertial navigation (config `navigation:`): the BMI055 and GNSS emulators fly a field
// survey, the real drivers decode them, and the estimator's pose on /navigation/pose must follow the
// simulated truth: within centimetres with RTK fixes, within the receiver's metre-level errors with
// standard ones. A hover never gives a heading, so it never aligns, and says so.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "record_test_support.hpp"
#include "strata/apps/navigation/imu_combiner.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/mcap/reader.hpp"

namespace strata::apps {
namespace {

using testing::fresh_dir;

std::string survey_yaml(const std::filesystem::path& out, const std::string& quality, const std::string& flight,
                        double seconds) {
  return "backend: sim\noutput_dir: " + out.string() + "\nrun: {duration_s: " + std::to_string(seconds) +
         ", seed: 2}\nhealth: {period_ms: 1000, print: false}\nsim: {world: field, flight: " + flight +
         "}\nrecord: {path: log.mcap, device_io: false}\n"
         "navigation: {imu: imu0, gnss: gnss0, origin: {latitude_deg: 47.3977, longitude_deg: 8.5456, height_m: 488}}\n"
         "devices:\n"
         "  - {name: imu0, kind: bmi055}\n"
         "  - {name: gnss0, kind: gnss, rate_hz: 5, period_ms: 5, quality: " + quality + "}\n";
}

struct PoseErrors {
  std::size_t poses = 0;
  double position_rmse_m = 0.0, position_max_m = 0.0, heading_max_deg = 0.0;
};

// Every /navigation/pose against the flight's truth at its time.
PoseErrors pose_errors(const std::filesystem::path& log, const std::string& flight) {
  PoseErrors e;
  auto scenario = SimScenario::create(ScenarioConfig{"field", flight}, 2);
  auto reader = core::mcap::McapReader::open_file(log.string());
  EXPECT_TRUE(scenario.ok() && reader.ok());
  if (!scenario.ok() || !reader.ok()) return e;
  reader.value().seek(core::Timestamp{0});
  core::ros2::DecodeScratch scratch({});
  core::mcap::MessageView m;
  double sum2 = 0.0;
  while (reader.value().next(m)) {
    if (m.channel->topic != "/navigation/pose") continue;
    core::ros2::PoseStamped p;
    EXPECT_TRUE(core::ros2::decode(m.data, p, scratch).ok());
    const sim::TrajectoryPoint truth = scenario.value()->trajectory().at(core::ros2::from_ros_time(p.header.stamp).to_seconds());
    const Eigen::Vector3d est(p.pose.position.x, p.pose.position.y, p.pose.position.z);
    const double d = (est - truth.p_world_body_m).norm();
    sum2 += d * d;
    e.position_max_m = std::max(e.position_max_m, d);
    const Eigen::Quaterniond q(p.pose.orientation.w, p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z);
    const Eigen::Vector3d nose_est = q * Eigen::Vector3d::UnitX(), nose_truth = truth.q_world_body * Eigen::Vector3d::UnitX();
    const double heading = std::atan2(nose_est.y(), nose_est.x()) - std::atan2(nose_truth.y(), nose_truth.x());
    e.heading_max_deg = std::max(e.heading_max_deg, std::abs(std::remainder(heading, 2.0 * M_PI)) * 180.0 / M_PI);
    ++e.poses;
  }
  e.position_rmse_m = e.poses ? std::sqrt(sum2 / static_cast<double>(e.poses)) : 0.0;
  return e;
}

TEST(Navigation, RtkSurveyFollowsTheTruthWithinCentimetres) {
  const auto dir = fresh_dir("nav_rtk");
  const RunSummary s = testing::run_daemon(testing::parse_or_fail(survey_yaml(dir, "rtk", "survey-100", 120.0)));
  EXPECT_EQ(s.allocations_after_startup, 0u);
  ASSERT_TRUE(s.navigation.enabled);
  ASSERT_TRUE(s.navigation.aligned);
  EXPECT_GT(s.navigation.aligned_at_s, 30.0);  // after the climb to 100 m, on the first line
  EXPECT_LT(s.navigation.aligned_at_s, 60.0);
  EXPECT_EQ(s.navigation.imu_rejected, 0u);
  EXPECT_EQ(s.navigation.input_drops, 0u);
  EXPECT_EQ(s.navigation.fixes_rejected, 0u);
  EXPECT_GT(s.navigation.fixes_fused, 300u);
  const PoseErrors e = pose_errors(dir / "log.mcap", "survey-100");
  EXPECT_EQ(e.poses, s.navigation.poses);
  EXPECT_GT(e.poses, 3000u);  // 50 Hz from the alignment on
  EXPECT_LT(e.position_rmse_m, 0.10);
  EXPECT_LT(e.position_max_m, 0.30);
  // Heading is only weakly observable from one antenna without a magnetometer: it is corrected in
  // the turns and wanders on the straight lines (about 11 degrees at worst here; docs/estimator.md).
  EXPECT_LT(e.heading_max_deg, 15.0);
  std::filesystem::remove_all(dir);
}

TEST(Navigation, StandardGnssKeepsTheReceiversMetreLevelErrors) {
  const auto dir = fresh_dir("nav_std");
  const RunSummary s = testing::run_daemon(testing::parse_or_fail(survey_yaml(dir, "standard", "survey-100", 120.0)));
  ASSERT_TRUE(s.navigation.aligned);
  const PoseErrors e = pose_errors(dir / "log.mcap", "survey-100");
  EXPECT_GT(e.poses, 3000u);
  EXPECT_LT(e.position_rmse_m, 5.0);
  EXPECT_LT(e.heading_max_deg, 20.0);
  std::filesystem::remove_all(dir);
}

TEST(Navigation, AHoverNeverAlignsAndSaysSo) {
  const auto dir = fresh_dir("nav_hover");
  const RunSummary s = testing::run_daemon(testing::parse_or_fail(survey_yaml(dir, "rtk", "hover", 20.0)));
  EXPECT_FALSE(s.navigation.aligned);
  EXPECT_EQ(s.navigation.poses, 0u);
  EXPECT_GT(s.navigation.fixes, 50u);
  bool warned = false;
  for (const std::string& w : s.warnings) warned = warned || w.find("never aligned") != std::string::npos;
  EXPECT_TRUE(warned);
  std::filesystem::remove_all(dir);
}

TEST(Navigation, ConfigurationNamesDevicesOfTheRightKind) {
  const std::string devices = "devices:\n  - {name: imu0, kind: bmi055}\n  - {name: gnss0, kind: gnss}\n";
  auto missing = parse_config("output_dir: o\nnavigation: {imu: imu9, gnss: gnss0}\n" + devices, "n.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no device named 'imu9'"), std::string::npos) << missing.error().message;
  auto kind = parse_config("output_dir: o\nnavigation: {imu: gnss0, gnss: gnss0}\n" + devices, "n.yaml");
  ASSERT_FALSE(kind.ok());
  EXPECT_NE(kind.error().message.find("is a gnss device, not bmi055"), std::string::npos) << kind.error().message;
  auto origin = parse_config("output_dir: o\nnavigation: {imu: imu0, gnss: gnss0, origin: {latitude_deg: 95}}\n" + devices, "n.yaml");
  ASSERT_FALSE(origin.ok());
}

TEST(ImuCombiner, InterpolatesTheGyroscopeAtEachAccelerometerSampleAndAveragesGroups) {
  ImuCombiner c(2);
  // Gyroscope at 0, 1, 2 ... ms reading its own time in ms on x; accelerometer at 0.25, 0.75 ... ms.
  for (int k = 0; k <= 10; ++k) c.add_gyro(core::Timestamp{k * 1'000'000}, estimator::Vec3(k, 0.0, 0.0));
  for (int k = 0; k < 8; ++k) {
    const std::int64_t t_ns = 250'000 + k * 500'000;
    c.add_accel(core::Timestamp{t_ns}, estimator::Vec3(0.0, 0.0, static_cast<double>(k)));
  }
  estimator::ImuSample s;
  std::vector<estimator::ImuSample> out;
  while (c.pop(s)) out.push_back(s);
  ASSERT_EQ(out.size(), 4u);
  // Pairs (0.25, 0.75 ms), (1.25, 1.75 ms) ...: the gyro's mean is the mean time in ms.
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].t.ns, static_cast<std::int64_t>(750'000 + i * 1'000'000));
    EXPECT_NEAR(out[i].gyro_imu_rad_s.x(), 0.5 + static_cast<double>(i), 1e-12);
    EXPECT_NEAR(out[i].accel_imu_m_s2.z(), 0.5 + 2.0 * static_cast<double>(i), 1e-12);
  }
  // An accelerometer sample beyond the newest gyroscope sample waits for it.
  c.add_accel(core::Timestamp{12'000'000}, estimator::Vec3::Zero());
  c.add_accel(core::Timestamp{12'500'000}, estimator::Vec3::Zero());
  EXPECT_FALSE(c.pop(s));
  c.add_gyro(core::Timestamp{13'000'000}, estimator::Vec3::Zero());
  EXPECT_TRUE(c.pop(s));
  c.add_gyro(core::Timestamp{13'000'000}, estimator::Vec3::Zero());  // not after the previous one
  EXPECT_EQ(c.counters().out_of_order, 1u);
}

}  // namespace
}  // namespace strata::apps

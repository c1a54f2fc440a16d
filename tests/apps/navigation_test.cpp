// The daemon's inertial navigation (config `navigation:`): the BMI055 and GNSS emulators fly a field
// survey, the real drivers decode them, and the estimator's pose on /navigation/pose must follow the
// simulated truth: within centimetres with RTK fixes, within the receiver's metre-level errors with
// standard ones. A hover never gives a heading, so it never aligns, and says so.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "record_test_support.hpp"
#include "strata/apps/navigation/imu_combiner.hpp"
#include "strata/apps/navigation/navigation_task.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/mcap/reader.hpp"
#include "strata/core/random.hpp"
#include "strata/estimator/geo/local_geodetic_frame.hpp"
#include "strata/sim/flights/multirotor_attitude.hpp"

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
  double position_rmse_m = 0.0, position_max_m = 0.0, heading_max_deg = 0.0, heading_max_after_turns_deg = 0.0;
};

double heading_error_deg(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_truth) {
  const Eigen::Vector3d nose_est = q_est * Eigen::Vector3d::UnitX(), nose_truth = q_truth * Eigen::Vector3d::UnitX();
  const double heading = std::atan2(nose_est.y(), nose_est.x()) - std::atan2(nose_truth.y(), nose_truth.x());
  return std::remainder(heading, 2.0 * M_PI) * 180.0 / M_PI;
}

// On a survey line: fast, not turning, not accelerating.
bool on_a_line(const sim::TrajectoryPoint& truth) {
  return truth.v_world_m_s.head<2>().norm() > 10.0 && truth.omega_body_rad_s.norm() < 1e-3 && truth.a_world_m_s2.norm() < 1e-3;
}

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
    const double heading = std::abs(heading_error_deg(q, truth.q_world_body));
    e.heading_max_deg = std::max(e.heading_max_deg, heading);
    // After the first two turns the filter knows the gyroscope's z offset and the heading.
    if (truth.t_s > 80.0) e.heading_max_after_turns_deg = std::max(e.heading_max_after_turns_deg, heading);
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
  // The survey stands 10 s on the ground first and the emulated gyroscope has a seeded turn-on offset
  // of datasheet size: a ground start, the offset measured at rest (docs/estimator.md). The heading
  // stays within 2.5 degrees through the first turn (it trades against the accelerometer's offset
  // there) and within 0.43 degrees after the first two.
  EXPECT_TRUE(s.navigation.gyro_calibrated);
  EXPECT_GE(s.navigation.gyro_still_s, 9.0);
  EXPECT_LT(e.heading_max_deg, 4.0);
  EXPECT_LT(e.heading_max_after_turns_deg, 1.0);
  std::filesystem::remove_all(dir);
}

// A ground start: the survey flown after 10 s standing on the ground, the IMU carrying a
// datasheet-sized turn-on offset. The samples go straight into the task (no drivers): the IMU's truth
// at 2 kHz with the BMI055's noise, RTK fixes at 5 Hz stamped 10 ms late.
TEST(Navigation, AGroundStartMeasuresTheGyroOffsetAndHoldsTheHeadingOnTheLines) {
  constexpr double kEnd_s = 130.0, kImuRate_hz = 2000.0;
  auto scenario = SimScenario::create(ScenarioConfig{"field", "survey-100"}, 2);  // 10 s on the ground first
  ASSERT_TRUE(scenario.ok());
  const sim::Trajectory& flight = scenario.value()->trajectory();
  const auto truth_at = [&](double t_s) { return flight.at(t_s); };
  NavigationConfig config;
  config.imu = "imu0";
  config.gnss = "gnss0";
  config.has_origin = true;
  config.origin_latitude_deg = 47.3977;
  config.origin_longitude_deg = 8.5456;
  config.origin_height_m = 488.0;
  auto created = NavigationTask::create(config);
  ASSERT_TRUE(created.ok());
  NavigationTask& task = *created.value();
  task.set_antenna(estimator::Vec3::Zero(), 115200);
  PoseQueue poses;
  task.set_pose_output(poses);
  auto frame = estimator::geo::LocalGeodeticFrame::create({47.3977, 8.5456, 488.0});
  ASSERT_TRUE(frame.ok());

  const Eigen::Vector3d gyro_offset(0.012, -0.015, 0.017);  // rad/s, about the datasheet's 1 deg/s
  const double gyro_sigma = 0.014 * M_PI / 180.0 * std::sqrt(523.0), accel_sigma = 150e-6 * 9.80665 * std::sqrt(1000.0);
  core::Rng rng(3);
  const auto noise = [&](double sigma) -> Eigen::Vector3d {
    Eigen::Vector3d n;
    for (int i = 0; i < 3; ++i) n[i] = sigma * rng.normal();  // drawn in order, whatever the compiler
    return n;
  };
  double sum2 = 0.0, max_deg = 0.0;
  int on_lines = 0;
  const auto drain = [&] {
    TimedPose pose;
    while (poses.try_pop(pose)) {
      const sim::TrajectoryPoint truth = truth_at(pose.t.to_seconds());
      if (!on_a_line(truth)) continue;
      const double e = heading_error_deg(pose.q_world_body, truth.q_world_body);
      sum2 += e * e;
      max_deg = std::max(max_deg, std::abs(e));
      ++on_lines;
    }
  };
  const std::int64_t steps = static_cast<std::int64_t>(kEnd_s * kImuRate_hz);
  for (std::int64_t k = 1; k <= steps; ++k) {
    const core::Timestamp t{k * 500'000};
    const sim::TrajectoryPoint p = truth_at(t.to_seconds());
    const sim::ImuTruth imu = sim::imu_truth(p, sim::standard_gravity_world_m_s2());
    task.push_inertial({t, true, imu.gyro_body_rad_s + gyro_offset + noise(gyro_sigma)});
    task.push_inertial({t, false, imu.accel_body_m_s2 + noise(accel_sigma)});
    if (k % 400 == 20) {  // 10 ms after each 200 ms epoch
      const core::Timestamp epoch{t.ns - 10'000'000};
      const sim::TrajectoryPoint at_epoch = truth_at(epoch.to_seconds());
      Eigen::Vector3d p_enu = at_epoch.p_world_body_m + noise(0.01);
      p_enu.z() += std::sqrt(3.0) * 0.01 * rng.normal();  // 2 cm vertical in all
      auto llh = frame.value().enu_to_wgs84(p_enu);
      ASSERT_TRUE(llh.ok());
      drivers::gnss::GnssFix fix;
      fix.time = t;
      fix.pvt.itow_ms = static_cast<std::uint32_t>(200'000'000 + epoch.ns / 1'000'000);
      fix.pvt.fix_type = drivers::gnss::FixType::fix_3d;
      fix.pvt.gnss_fix_ok = true;
      fix.pvt.latitude_deg = llh.value().latitude_deg;
      fix.pvt.longitude_deg = llh.value().longitude_deg;
      fix.pvt.height_ellipsoid_m = llh.value().height_m;
      fix.pvt.horizontal_accuracy_m = 0.014;
      fix.pvt.vertical_accuracy_m = 0.02;
      fix.pvt.speed_accuracy_mps = 0.05;
      fix.pvt.velocity_east_mps = at_epoch.v_world_m_s.x();
      fix.pvt.velocity_north_mps = at_epoch.v_world_m_s.y();
      fix.pvt.velocity_down_mps = -at_epoch.v_world_m_s.z();
      task.push_fix(fix);
    }
    if (k % 10 == 0) {  // the task runs every 5 ms
      task.step(t);
      drain();
    }
  }
  const NavigationStatus s = task.status();
  ASSERT_TRUE(s.aligned);
  EXPECT_TRUE(s.gyro_calibrated);
  EXPECT_GE(s.gyro_still_s, 9.0);  // the whole rest but the window the take-off fell in
  EXPECT_EQ(s.fixes_gated, 0u);
  EXPECT_EQ(s.input_drops, 0u);
  ASSERT_GT(on_lines, 2000);
  // 0.28 deg RMS and 0.69 deg at worst with this noise; over ten noise seeds 0.13-0.94 deg RMS and
  // 0.57-2.2 deg at worst (the first turn trades heading against the accelerometer offset).
  const double rms_deg = std::sqrt(sum2 / on_lines);
  EXPECT_LT(rms_deg, 0.5) << "max " << max_deg;
  EXPECT_LT(max_deg, 1.0);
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

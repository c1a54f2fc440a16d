// The sim backend with a scenario (`sim:`, strata sim): the emulators follow one flight through one
// world, the log carries /truth/pose, a seed gives the same log twice, and what the sensors report
// agrees with the world they fly through.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "record_test_support.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/mcap/reader.hpp"

namespace strata::apps {
namespace {

using testing::fresh_dir;

std::string room_yaml(const std::filesystem::path& out, int seed) {
  return "backend: sim\noutput_dir: " + out.string() + "\nrun: {duration_s: 2, seed: " + std::to_string(seed) +
         "}\nhealth: {period_ms: 1000, print: false}\nsim: {world: room, flight: hover}\n"
         "record: {path: log.mcap}\ndevices:\n"
         "  - {name: imu0, kind: bmi055}\n"
         "  - {name: lidar0, kind: rplidar, model: a2m8, mode: sensitivity}\n"
         "  - {name: depth0, kind: d435i, width: 256, height: 144, fps: 15}\n";
}

TEST(SimScenario, TheSameSeedGivesTheSameLogAndAnotherSeedAnotherOne) {
  const auto dir = fresh_dir("scenario_seed");
  for (const char* run : {"a", "b"}) {
    const RunSummary s = testing::run_daemon(testing::parse_or_fail(room_yaml(dir / run, 3)));
    EXPECT_EQ(s.allocations_after_startup, 0u);
    EXPECT_EQ(s.record.drops, 0u);
  }
  testing::run_daemon(testing::parse_or_fail(room_yaml(dir / "c", 4)));
  const auto a = testing::read_bytes(dir / "a" / "log.mcap");
  ASSERT_GT(a.size(), 100000u);
  EXPECT_EQ(a, testing::read_bytes(dir / "b" / "log.mcap"));
  EXPECT_NE(a, testing::read_bytes(dir / "c" / "log.mcap"));
  std::filesystem::remove_all(dir);
}

TEST(SimScenario, TruthFollowsTheFlightAndTheSensorsSeeTheRoom) {
  const auto dir = fresh_dir("scenario_room");
  testing::run_daemon(testing::parse_or_fail(room_yaml(dir, 5)));
  auto scenario = SimScenario::create(ScenarioConfig{"room", "hover"}, 5);
  ASSERT_TRUE(scenario.ok());
  auto reader = core::mcap::McapReader::open_file((dir / "log.mcap").string());
  ASSERT_TRUE(reader.ok());
  reader.value().seek(core::Timestamp{0});
  static std::array<std::byte, 1 << 20> storage;
  core::ros2::DecodeScratch scratch(storage);
  core::mcap::MessageView m;
  int poses = 0, scans = 0;
  std::size_t returns = 0, beams = 0;
  double worst_pose_error_m = 0.0;
  while (reader.value().next(m)) {
    if (m.channel->topic == "/truth/pose") {
      core::ros2::PoseStamped pose;
      ASSERT_TRUE(core::ros2::decode(m.data, pose, scratch).ok());
      const sim::TrajectoryPoint p = scenario.value()->trajectory().at(m.log_time.to_seconds());
      worst_pose_error_m = std::max(worst_pose_error_m, (p.p_world_body_m - Eigen::Vector3d(pose.pose.position.x, pose.pose.position.y,
                                                                                            pose.pose.position.z)).norm());
      ++poses;
    } else if (m.channel->topic == "/lidar0/scan") {
      core::ros2::LaserScan scan;
      scratch.reset();
      ASSERT_TRUE(core::ros2::decode(m.data, scan, scratch).ok());
      // Inside a closed 6 x 4 m room every beam meets a wall or furniture within the diagonal.
      for (float r : scan.ranges) {
        ++beams;
        if (std::isfinite(r)) {
          ++returns;
          EXPECT_GT(r, 0.1f);
          EXPECT_LT(r, 7.5f);
        }
      }
      ++scans;
    }
  }
  EXPECT_EQ(poses, 200);  // 100 Hz for 2 s
  EXPECT_LT(worst_pose_error_m, 1e-12);
  EXPECT_GE(scans, 10);
  EXPECT_GT(static_cast<double>(returns), 0.95 * static_cast<double>(beams));
  std::filesystem::remove_all(dir);
}

TEST(SimScenario, TheGimbalCamerasIntrinsicsGoIntoItsCameraInfo) {
  const auto dir = fresh_dir("scenario_intrinsics");
  const std::string yaml = "backend: sim\noutput_dir: " + dir.string() +
                           "\nrun: {duration_s: 1.2}\nhealth: {print: false}\nsim: {world: field, flight: hover}\n"
                           "record: {path: log.mcap, device_io: false}\ndevices:\n"
                           "  - {name: cam0, kind: gimbal, width: 64, height: 48,\n"
                           "     intrinsics: {fx: 52, fy: 51, cx: 31.5, cy: 23.5, k1: -0.1, p2: 0.001}}\n";
  testing::run_daemon(testing::parse_or_fail(yaml));
  auto reader = core::mcap::McapReader::open_file((dir / "log.mcap").string());
  ASSERT_TRUE(reader.ok());
  reader.value().seek(core::Timestamp{0});
  static std::array<std::byte, 4096> storage;
  core::ros2::DecodeScratch scratch(storage);
  core::mcap::MessageView m;
  int infos = 0;
  while (reader.value().next(m)) {
    if (m.channel->topic != "/cam0/camera_info") continue;
    core::ros2::CameraInfo info;
    scratch.reset();
    ASSERT_TRUE(core::ros2::decode(m.data, info, scratch).ok());
    EXPECT_EQ(info.k[0], 52.0);
    EXPECT_EQ(info.k[4], 51.0);
    EXPECT_EQ(info.k[2], 31.5);
    ASSERT_EQ(info.d.size(), 5u);
    EXPECT_EQ(info.d[0], -0.1);
    EXPECT_EQ(info.d[3], 0.001);
    EXPECT_EQ(info.distortion_model, "plumb_bob");
    ++infos;
  }
  EXPECT_GE(infos, 2);
  std::filesystem::remove_all(dir);
}

// The recorded depth image is millimetres whatever the device's unit (the D435i can be set to 100 µm).
std::vector<std::vector<std::uint16_t>> recorded_depth_mm(const std::filesystem::path& log) {
  std::vector<std::vector<std::uint16_t>> frames;
  auto reader = core::mcap::McapReader::open_file(log.string());
  EXPECT_TRUE(reader.ok());
  if (!reader.ok()) return frames;
  reader.value().seek(core::Timestamp{0});
  core::ros2::DecodeScratch scratch({});
  core::mcap::MessageView m;
  while (reader.value().next(m)) {
    if (m.channel->topic != "/depth0/image") continue;
    core::ros2::Image image;
    EXPECT_TRUE(core::ros2::decode(m.data, image, scratch).ok());
    EXPECT_EQ(image.encoding, "16UC1");
    std::vector<std::uint16_t> mm(image.data.size() / 2);
    for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(image.data[2 * i] | (image.data[2 * i + 1] << 8));
    frames.push_back(std::move(mm));
  }
  return frames;
}

TEST(SimScenario, DepthIsRecordedInMillimetresWhateverTheDevicesUnit) {
  const auto dir = fresh_dir("scenario_depth_units");
  for (const char* units : {"1000", "100"}) {
    const std::string yaml = "backend: sim\noutput_dir: " + (dir / units).string() +
                             "\nrun: {duration_s: 0.5, seed: 4}\nhealth: {print: false}\nsim: {world: room, flight: hover}\n"
                             "record: {path: log.mcap, device_io: false}\ndevices:\n"
                             "  - {name: depth0, kind: d435i, width: 256, height: 144, fps: 15, depth_units_um: " +
                             std::string(units) + "}\n";
    testing::run_daemon(testing::parse_or_fail(yaml));
  }
  const auto mm = recorded_depth_mm(dir / "1000" / "log.mcap");
  const auto fine = recorded_depth_mm(dir / "100" / "log.mcap");
  ASSERT_GE(mm.size(), 5u);
  ASSERT_EQ(fine.size(), mm.size());
  std::size_t valid = 0;
  for (std::size_t f = 0; f < mm.size(); ++f) {
    ASSERT_EQ(fine[f].size(), mm[f].size());
    for (std::size_t i = 0; i < mm[f].size(); ++i) {
      // The same scene and noise, quantised to 0.1 mm instead of 1 mm, then given in millimetres.
      if (mm[f][i] == 0 || fine[f][i] == 0) continue;
      ASSERT_NEAR(fine[f][i], mm[f][i], 1) << "frame " << f << " pixel " << i;
      ++valid;
    }
  }
  EXPECT_GT(valid, 10'000u);
  std::filesystem::remove_all(dir);
}

TEST(SimScenario, ConfigurationErrorsNameTheWorldAndItsFlights) {
  auto wrong_backend = parse_config("backend: linux\noutput_dir: o\nsim: {world: mine}\n", "s.yaml");
  ASSERT_FALSE(wrong_backend.ok());
  EXPECT_NE(wrong_backend.error().message.find("only with backend: sim"), std::string::npos);
  auto unknown = parse_config("output_dir: o\nsim: {world: moon}\n", "s.yaml");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("'mine', 'field' or 'room'"), std::string::npos);
  auto flight = SimScenario::create(ScenarioConfig{"mine", "survey-100"}, 1);
  ASSERT_FALSE(flight.ok());
  EXPECT_NE(flight.error().message.find("roadway, hover"), std::string::npos) << flight.error().message;
  auto survey = SimScenario::create(ScenarioConfig{"field", ""}, 1);
  ASSERT_TRUE(survey.ok()) << survey.error().message;
  EXPECT_EQ(survey.value()->flight_name(), "survey-100");
  // The survey is flown over the field ([0, 400] x [0, 300] m) at about 100 m above it.
  const sim::TrajectoryPoint mid = survey.value()->trajectory().at(survey.value()->duration_s() / 2.0);
  EXPECT_GT(mid.p_world_body_m.x(), -150.0);
  EXPECT_LT(mid.p_world_body_m.x(), 550.0);
  EXPECT_GT(mid.p_world_body_m.y(), 0.0);
  EXPECT_LT(mid.p_world_body_m.y(), 300.0);
  EXPECT_NEAR(mid.p_world_body_m.z(), 100.0, 15.0);
}

}  // namespace
}  // namespace strata::apps

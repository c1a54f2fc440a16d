// The RPLIDAR emulator in scene mode, at the emulator's bytes: standard-scan nodes decoded here and
// compared with the room's analytic geometry, World::raycast, the mine's section and the return model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "scene_helpers.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/sim/flights/roadway_flight.hpp"
#include "strata/sim/rplidar_emulator.hpp"
#include "strata/sim/world/mine_world.hpp"
#include "strata/sim/world/room_world.hpp"

namespace strata::sim {
namespace {

using core::Duration;
using core::Timestamp;
using testing::PlaneWorld;
using testing::StaticTrajectory;
using testing::yaw_pitch_roll;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Node {
  double angle_deg;
  double range_mm;
  int quality;
};

class Capture final : public hal::soft::SerialTxSink {
 public:
  Capture() { bytes.reserve(1 << 20); }
  std::size_t send(std::span<const std::uint8_t> b, Timestamp) override {
    const std::size_t n = std::min(b.size(), bytes.capacity() - bytes.size());
    bytes.insert(bytes.end(), b.begin(), b.begin() + static_cast<long>(n));
    return n;
  }
  std::vector<std::uint8_t> bytes;
};

// Standard nodes after the 7-byte descriptor.
std::vector<Node> decode_nodes(const std::vector<std::uint8_t>& b) {
  std::vector<Node> nodes;
  for (std::size_t i = 7; i + 5 <= b.size(); i += 5) {
    const unsigned angle_q6 = (b[i + 1] >> 1) | (static_cast<unsigned>(b[i + 2]) << 7);
    const unsigned q2 = b[i + 3] | (static_cast<unsigned>(b[i + 4]) << 8);
    nodes.push_back({angle_q6 / 64.0, q2 / 4.0, b[i] >> 2});
  }
  return nodes;
}

RplidarScene scene_of(const world::World& w, const Trajectory& t) {
  RplidarScene s;
  s.scene = {&w, &t};
  s.angular_jitter_deg = 0.0;
  return s;
}

// One second of a standard scan (2000 samples) after spin-up.
std::vector<Node> scan(RplidarEmulator& e, Capture& line) {
  e.on_modem_lines(false, false, Timestamp{});
  const std::uint8_t scan_request[2] = {0xA5, 0x20};
  e.on_host_bytes(scan_request, Timestamp{} + Duration::milliseconds(800));
  e.produce(Timestamp{} + Duration::milliseconds(1900), line);
  return decode_nodes(line.bytes);
}

// Distance from (x, y) along a bearing to the walls of [0, sx] x [0, sy].
double rectangle_range_m(double x, double y, double bearing, double sx, double sy) {
  const double c = std::cos(bearing), s = std::sin(bearing);
  double t = 1e9;
  if (c > 1e-12) t = std::min(t, (sx - x) / c);
  if (c < -1e-12) t = std::min(t, -x / c);
  if (s > 1e-12) t = std::min(t, (sy - y) / s);
  if (s < -1e-12) t = std::min(t, -y / s);
  return t;
}

TEST(RplidarScene, LevelScanInTheRoomMatchesItsWalls) {
  const world::RoomWorld room(3);
  // Above the furniture (the cabinet is 2 m high), turned 30° from the room's x axis.
  const double yaw = 30.0 * kDeg;
  const StaticTrajectory vehicle({2.5, 1.5, 2.2}, yaw_pitch_roll(yaw, 0.0, 0.0));
  RplidarEmulatorConfig config;
  config.range_noise_mm = 0.0;
  config.scene = scene_of(room, vehicle);
  config.scene->mount.p_body_sensor_m = {0.2, 0.1, 0.1};  // the lever arm moves the origin
  RplidarEmulator e(config);
  Capture line;
  const std::vector<Node> nodes = scan(e, line);
  ASSERT_GT(nodes.size(), 1900u);
  const double x0 = 2.5 + 0.2 * std::cos(yaw) - 0.1 * std::sin(yaw), y0 = 1.5 + 0.2 * std::sin(yaw) + 0.1 * std::cos(yaw);
  int compared = 0;
  for (const Node& n : nodes) {
    const double bearing = yaw - n.angle_deg * kDeg;
    const double expected_m = rectangle_range_m(x0, y0, bearing, 6.0, 4.0);
    // Skip beams that graze a corner, where a 1/64° angle quantum changes the wall.
    const double to_corner = std::min({std::abs(std::remainder(bearing - std::atan2(4.0 - y0, 6.0 - x0), 2 * std::numbers::pi)),
                                       std::abs(std::remainder(bearing - std::atan2(4.0 - y0, -x0), 2 * std::numbers::pi)),
                                       std::abs(std::remainder(bearing - std::atan2(-y0, -x0), 2 * std::numbers::pi)),
                                       std::abs(std::remainder(bearing - std::atan2(-y0, 6.0 - x0), 2 * std::numbers::pi))});
    if (to_corner < 1.0 * kDeg) continue;
    ASSERT_GT(n.range_mm, 0.0) << n.angle_deg;
    EXPECT_NEAR(n.range_mm, expected_m * 1000.0, 2.0) << n.angle_deg;
    EXPECT_GT(n.quality, 30);
    ++compared;
  }
  EXPECT_GT(compared, 1800);
}

TEST(RplidarScene, TiltedBeamsAreTheWorldsRaycasts) {
  const world::RoomWorld room(3);
  const StaticTrajectory vehicle({3.0, 2.0, 1.4}, yaw_pitch_roll(0.4, 0.25, -0.35));
  RplidarEmulatorConfig config;
  config.scene = scene_of(room, vehicle);
  config.scene->mount.q_body_sensor = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  const RplidarEmulator e(config);
  const Eigen::Matrix3d R_world_sensor =
      (yaw_pitch_roll(0.4, 0.25, -0.35) * config.scene->mount.q_body_sensor).toRotationMatrix();
  for (double angle_deg = 0.0; angle_deg < 360.0; angle_deg += 7.3) {
    const RplidarBeamTruth b = e.beam_truth(Timestamp{} + Duration::seconds(1), angle_deg);
    const Eigen::Vector3d d = R_world_sensor * Eigen::Vector3d(std::cos(angle_deg * kDeg), -std::sin(angle_deg * kDeg), 0.0);
    EXPECT_LT((b.direction_world - d).norm(), 1e-12);
    const auto hit = room.raycast(Eigen::Vector3d(3.0, 2.0, 1.4), d, 12.0);
    ASSERT_TRUE(hit.has_value());
    ASSERT_TRUE(b.hit.has_value());
    EXPECT_NEAR(b.hit->range_m, hit->range_m, 1e-9);
    // The end point lies on a surface of the room: a wall, the floor, the ceiling or a piece of furniture.
    const Eigen::Vector3d p = Eigen::Vector3d(3.0, 2.0, 1.4) + hit->range_m * d;
    const bool on_shell = std::abs(p.x()) < 1e-9 || std::abs(p.x() - 6.0) < 1e-9 || std::abs(p.y()) < 1e-9 ||
                          std::abs(p.y() - 4.0) < 1e-9 || std::abs(p.z()) < 1e-9 || std::abs(p.z() - 2.7) < 1e-9;
    bool on_furniture = false;
    for (const world::RoomBox& box : room.furniture()) {
      on_furniture |= ((p.array() >= box.min_m.array() - 1e-9).all() && (p.array() <= box.max_m.array() + 1e-9).all());
    }
    EXPECT_TRUE(on_shell || on_furniture) << p.transpose();
  }
}

TEST(RplidarScene, SideBeamsInTheMinesStraightRoadwayMeetItsWalls) {
  const auto mine = std::move(world::MineWorld::create({}, 1)).value();
  auto flight = roadway_flight(mine->centreline_waypoints(), 2.0, 1.0);
  ASSERT_TRUE(flight.ok());
  RplidarEmulatorConfig config;
  config.scene = scene_of(*mine, flight.value());
  const RplidarEmulator e(config);
  // From 20 s to 60 s the vehicle is in the straight 80 m roadway heading +x, near the centreline.
  for (double t_s = 20.0; t_s < 60.0; t_s += 0.7) {
    const Timestamp t = Timestamp{} + Duration::from_seconds(t_s);
    const TrajectoryPoint p = flight.value().at(t_s);
    for (const double angle_deg : {90.0, 270.0}) {  // right, then left
      const RplidarBeamTruth b = e.beam_truth(t, angle_deg);
      ASSERT_GT(b.range_m, 0.0);
      const double wall_y = angle_deg == 90.0 ? -1.75 : 1.75;
      const double nominal_m = std::abs(wall_y - p.p_world_body_m.y()) / std::abs(b.direction_world.y());
      // Relief up to 5 cm; a steel set stands 15 cm out of the wall.
      EXPECT_GT(b.range_m, nominal_m - 0.15 - 0.05 - 1e-6) << t_s;
      EXPECT_LT(b.range_m, nominal_m + 0.05 + 1e-6) << t_s;
    }
  }
}

TEST(RplidarScene, ReturnModelDropsDarkFarAndNearSurfaces) {
  const StaticTrajectory vehicle({0.0, 0.0, 0.0}, Eigen::Quaterniond::Identity());
  const auto beam_at = [&](double distance_m, double albedo) {
    const PlaneWorld wall(Eigen::Vector3d::UnitX(), distance_m, albedo);
    RplidarEmulatorConfig config;
    config.scene = scene_of(wall, vehicle);
    return RplidarEmulator(config).beam_truth(Timestamp{}, 0.0);
  };
  // s = albedo · cos i · (12 / r)² / 0.1: white at 8 m returns, quality 15 + 8 log2(11.25) = 43.
  EXPECT_NEAR(beam_at(8.0, 0.5).range_m, 8.0, 1e-9);
  EXPECT_EQ(beam_at(8.0, 0.5).quality, 43);
  EXPECT_GT(beam_at(4.0, 0.02).range_m, 0.0);     // s = 1.8
  EXPECT_EQ(beam_at(8.0, 0.02).range_m, 0.0);     // s = 0.45: too dark that far
  EXPECT_EQ(beam_at(8.0, 0.02).quality, 0);
  EXPECT_EQ(beam_at(0.1, 0.9).range_m, 0.0);      // inside the 0.15 m minimum
  EXPECT_EQ(beam_at(12.5, 1.0).range_m, 0.0);     // beyond 12 m
  EXPECT_LT(beam_at(6.0, 0.3).quality, beam_at(3.0, 0.3).quality);
  // Incidence: at 60° the wall 5 m away is 10 m off and returns cos 60° of the signal.
  const PlaneWorld wall(Eigen::Vector3d::UnitX(), 5.0, 0.5);
  RplidarEmulatorConfig config;
  config.scene = scene_of(wall, vehicle);
  const RplidarEmulator e(config);
  EXPECT_EQ(e.beam_truth(Timestamp{}, 0.0).quality, std::lround(15.0 + 8.0 * std::log2(0.5 * 5.76 / 0.1)));
  EXPECT_EQ(e.beam_truth(Timestamp{}, 60.0).quality, std::lround(15.0 + 8.0 * std::log2(0.5 * 0.5 * 1.44 / 0.1)));
}

TEST(RplidarScene, RangeNoiseHasItsSigma) {
  const PlaneWorld wall(Eigen::Vector3d::UnitX(), 3.0, 0.6);
  const StaticTrajectory vehicle({0.0, 0.0, 0.0}, Eigen::Quaterniond::Identity());
  RplidarEmulatorConfig config;
  config.range_noise_mm = 8.0;
  config.scene = scene_of(wall, vehicle);
  RplidarEmulator e(config);
  Capture line;
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (const Node& node : scan(e, line)) {
    const double c = std::cos(node.angle_deg * kDeg);
    if (node.range_mm == 0.0 || c < 0.5) continue;
    const double error_mm = node.range_mm - 3000.0 / std::cos(std::round(node.angle_deg * 64.0) / 64.0 * kDeg);
    sum += error_mm;
    sum_sq += error_mm * error_mm;
    ++n;
  }
  ASSERT_GT(n, 500);
  const double mean = sum / n, sigma = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 1.5);
  EXPECT_NEAR(sigma, 8.0, 8.0 * 0.15);
}

TEST(RplidarScene, SameSeedSameBytesAndNoAllocationsWhileScanning) {
  const auto mine = std::move(world::MineWorld::create({}, 1)).value();
  auto flight = roadway_flight(mine->centreline_waypoints(), 2.0, 1.0);
  ASSERT_TRUE(flight.ok());
  RplidarEmulatorConfig config;
  config.scene = scene_of(*mine, flight.value());
  config.scene->angular_jitter_deg = 0.1;
  RplidarEmulator a(config), b(config);
  Capture line_a, line_b;
  (void)scan(a, line_a);
  (void)scan(b, line_b);
  EXPECT_EQ(line_a.bytes, line_b.bytes);
  EXPECT_GT(line_a.bytes.size(), 9000u);
  // Express scans (ultra capsules) for 2 s more, allocation-free.
  const std::uint8_t express[9] = {0xA5, 0x82, 0x05, 3, 0, 0, 0, 0, static_cast<std::uint8_t>(0xA5 ^ 0x82 ^ 0x05 ^ 3)};
  a.on_host_bytes(express, Timestamp{} + Duration::seconds(2));
  line_a.bytes.clear();
  Timestamp now = Timestamp{} + Duration::seconds(2);
  core::ScopedAllocationFreeze freeze;
  for (int i = 0; i < 200; ++i) {
    now += Duration::milliseconds(10);
    a.produce(now, line_a);
  }
  EXPECT_EQ(freeze.allocations(), 0u);
  EXPECT_GT(a.counters().capsules, 150u);
}

}  // namespace
}  // namespace strata::sim

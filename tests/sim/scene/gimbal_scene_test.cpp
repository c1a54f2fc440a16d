// The gimbal emulator on a moving vehicle: fixed-frame commands are held in NED while the vehicle
// turns, body-frame ones turn with it, and the world camera sees through the gimbal's lagging attitude.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "scene_helpers.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/drivers/gimbal/dronecan_transport.hpp"
#include "strata/drivers/gimbal/gimbal_messages.hpp"
#include "strata/sim/dronecan_gimbal_emulator.hpp"
#include "strata/sim/world_camera.hpp"

namespace strata::sim {
namespace {

using core::Duration;
using core::Timestamp;
namespace gimbal = drivers::gimbal;
constexpr double kPi = 3.14159265358979323846;

// An AngularCommand from node 10, as the driver frames it.
void command(DroneCanGimbalEmulator& e, gimbal::GimbalMode mode, double pitch_rad, Timestamp now, std::uint8_t tid) {
  gimbal::AngularCommand c;
  c.mode = mode;
  c.quaternion = {0.0f, static_cast<float>(std::sin(pitch_rad / 2)), 0.0f, static_cast<float>(std::cos(pitch_rad / 2))};
  std::array<std::uint8_t, gimbal::kAngularCommandBytes> payload{};
  gimbal::encode_angular_command(c, payload);
  std::array<hal::CanFrame, 4> frames{};
  const std::size_t n = gimbal::encode_transfer({24, gimbal::kAngularCommandDataTypeId, 10}, tid,
                                                gimbal::kAngularCommandSignature, payload, frames);
  ASSERT_GT(n, 1u);
  for (std::size_t i = 0; i < n; ++i) e.on_frame(frames[i], now);
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

// Where the camera looks (its optical axis) in the world.
Eigen::Vector3d optical_axis(const WorldCamera& camera, Timestamp t) { return camera.T_world_camera(t).linear().col(2); }

struct Rig {
  explicit Rig(const Trajectory& vehicle) : emulator(gimbal_config(vehicle)), camera(camera_config(vehicle), &emulator) {}
  static GimbalEmulatorConfig gimbal_config(const Trajectory& vehicle) {
    GimbalEmulatorConfig c;
    c.trajectory = &vehicle;
    return c;
  }
  static WorldCameraConfig camera_config(const Trajectory& vehicle) {
    WorldCameraConfig c;
    c.scene = {&world, &vehicle};
    c.intrinsics = {64, 48, 50.0, 50.0, 31.5, 23.5, 0.0, 0.0, 0.0, 0.0, 0.0};  // only its pose is used
    return c;
  }
  static inline const testing::PlaneWorld world{-Eigen::Vector3d::UnitZ(), 0.0, 0.5};
  DroneCanGimbalEmulator emulator;
  WorldCamera camera;
};

TEST(GimbalScene, FixedFrameNadirStaysNadirWhileTheVehicleTurnsAndTilts) {
  const HarmonicTrajectory vehicle(HarmonicMotion{});
  Rig rig(vehicle);
  command(rig.emulator, gimbal::GimbalMode::orientation_fixed_frame, -kPi / 2, Timestamp::from_seconds(1.0), 0);
  for (double t_s = 3.0; t_s < 60.0; t_s += 0.37) {
    const Timestamp t = Timestamp::from_seconds(t_s);
    // float16 commands hold the angle to about 0.05°.
    EXPECT_LT(angle_between(optical_axis(rig.camera, t), -Eigen::Vector3d::UnitZ()), 0.1 * kPi / 180.0) << t_s;
  }
  // The attitude it reports in the body frame is not constant: the vehicle moves under it.
  const GimbalQuaternion a = rig.emulator.truth_at(Timestamp::from_seconds(10.0)),
                         b = rig.emulator.truth_at(Timestamp::from_seconds(14.0));
  EXPECT_LT(std::abs(a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w), 0.9999);
}

TEST(GimbalScene, BodyFrameNadirTurnsWithTheVehicle) {
  const HarmonicTrajectory vehicle(HarmonicMotion{});
  Rig rig(vehicle);
  command(rig.emulator, gimbal::GimbalMode::orientation_body_frame, -kPi / 2, Timestamp::from_seconds(1.0), 0);
  double largest_tilt = 0.0;
  for (double t_s = 3.0; t_s < 60.0; t_s += 0.37) {
    const Timestamp t = Timestamp::from_seconds(t_s);
    const Eigen::Vector3d body_down = -(vehicle.at(t_s).q_world_body * Eigen::Vector3d::UnitZ());
    EXPECT_LT(angle_between(optical_axis(rig.camera, t), body_down), 0.1 * kPi / 180.0) << t_s;
    largest_tilt = std::max(largest_tilt, std::acos(-body_down.z()));
  }
  EXPECT_GT(largest_tilt, 5.0 * kPi / 180.0);  // so that the two modes differ
}

TEST(GimbalScene, TheCameraSeesTheGimbalsLag) {
  const testing::StaticTrajectory vehicle({0.0, 0.0, 10.0}, Eigen::Quaterniond::Identity());
  Rig rig(vehicle);
  // From looking forward to nadir: after one time constant (0.15 s) 1 − 1/e of the 90° is done.
  command(rig.emulator, gimbal::GimbalMode::orientation_body_frame, -kPi / 2, Timestamp::from_seconds(1.0), 0);
  EXPECT_NEAR(angle_between(optical_axis(rig.camera, Timestamp::from_seconds(1.0)), Eigen::Vector3d::UnitX()), 0.0, 1e-6);
  const double after_tau = angle_between(optical_axis(rig.camera, Timestamp::from_seconds(1.15)), Eigen::Vector3d::UnitX());
  EXPECT_NEAR(after_tau, (1.0 - std::exp(-1.0)) * kPi / 2, 0.2 * kPi / 180.0);
  EXPECT_NEAR(angle_between(optical_axis(rig.camera, Timestamp::from_seconds(3.0)), -Eigen::Vector3d::UnitZ()), 0.0,
              0.1 * kPi / 180.0);
}

class CountingSink final : public hal::soft::CanFrameSink {
 public:
  void transmit(const hal::CanFrame&, Timestamp) override { ++frames; }
  std::size_t frames = 0;
};

TEST(GimbalScene, StatusOnAMovingVehicleWithoutAllocating) {
  const HarmonicTrajectory vehicle(HarmonicMotion{});
  Rig rig(vehicle);
  command(rig.emulator, gimbal::GimbalMode::orientation_fixed_frame, -kPi / 2, Timestamp::from_seconds(0.5), 0);
  CountingSink bus;
  rig.emulator.produce_frames(Timestamp::from_seconds(1.0), bus);
  core::ScopedAllocationFreeze freeze;
  for (int i = 1; i <= 200; ++i) {
    const Timestamp now = Timestamp::from_seconds(1.0 + 0.01 * i);
    rig.emulator.produce_frames(now, bus);
    if (i % 50 == 0) command(rig.emulator, gimbal::GimbalMode::orientation_fixed_frame, -kPi / 2 + 0.01 * i, now,
                             static_cast<std::uint8_t>(i / 50));
  }
  EXPECT_EQ(freeze.allocations(), 0u);
  EXPECT_GE(rig.emulator.status_sent(), 99u);  // 50 Hz over the 2 s
  EXPECT_EQ(rig.emulator.commands_received(), 5u);
}

}  // namespace
}  // namespace strata::sim

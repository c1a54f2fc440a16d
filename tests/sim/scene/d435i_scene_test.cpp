// The D435i emulator in scene mode: depth frames decoded from its UVC payloads against Intel's depth
// error formula and the invalid-pixel rules, and its IMU truth integrated back into the trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "scene_helpers.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/sim/d435i_emulator.hpp"
#include "strata/sim/flights/roadway_flight.hpp"
#include "strata/sim/world/mine_world.hpp"

namespace strata::sim {
namespace {

using core::Duration;
using core::Timestamp;
using testing::PlaneWorld;
using testing::StaticTrajectory;

// The depth optical frame (x right, y down, z forward) on a FLU body, looking forward.
Eigen::Quaterniond q_body_optical() {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return Eigen::Quaterniond(R);
}

D435iEmulatorConfig scene_config(const world::World& w, const Trajectory& t, std::uint16_t width = 640,
                                 std::uint16_t height = 480) {
  D435iEmulatorConfig c;
  c.width = width;
  c.height = height;
  c.scene = D435iScene{};
  c.scene->scene = {&w, &t};
  c.scene->depth_mount.q_body_sensor = q_body_optical();
  c.scene->imu_mount.q_body_sensor = q_body_optical();
  return c;
}

// Reads the next frame from the bulk endpoint (at most a second of virtual time later): its Z16 pixels.
struct DepthReader {
  explicit DepthReader(D435iEmulator& e) : emulator(e), buffer(e.depth_payload_bytes()) {}
  std::vector<std::uint16_t> next() {
    for (int i = 0; i < 1000; ++i) {
      now += Duration::milliseconds(1);
      const auto n = emulator.bulk(D435iEmulator::kDepthEndpoint, buffer, now);
      if (n.ok() && n.value() == buffer.size()) {
        std::vector<std::uint16_t> z((buffer.size() - D435iEmulator::kDepthHeaderBytes) / 2);
        for (std::size_t k = 0; k < z.size(); ++k) {
          z[k] = static_cast<std::uint16_t>(buffer[12 + 2 * k] | (buffer[12 + 2 * k + 1] << 8));
        }
        return z;
      }
    }
    return {};
  }
  D435iEmulator& emulator;
  std::vector<std::uint8_t> buffer;
  Timestamp now{};
};

double sigma_formula_m(const D435iEmulator& e, double z_m) {
  return z_m * z_m * 0.08 / (e.depth_intrinsics().fx_px * 0.05007);
}

TEST(D435iScene, DepthNoiseFollowsIntelsFormulaAndTheLeftBandIsInvalid) {
  const StaticTrajectory vehicle({0.0, 0.0, 0.0}, Eigen::Quaterniond::Identity());
  for (const double distance_m : {2.0, 4.0}) {
    const PlaneWorld wall(Eigen::Vector3d::UnitX(), distance_m, 0.5);
    D435iEmulator e(scene_config(wall, vehicle));
    DepthReader reader(e);
    double sum = 0.0, sum_sq = 0.0;
    std::size_t n = 0;
    const std::size_t band_px = static_cast<std::size_t>(std::ceil(e.depth_intrinsics().fx_px * 0.05007 / distance_m));
    for (int frame = 0; frame < 1; ++frame) {
      const std::vector<std::uint16_t> z = reader.next();
      ASSERT_EQ(z.size(), 640u * 480u);
      for (std::size_t v = 0; v < 480; ++v) {
        for (std::size_t u = 0; u < 640; ++u) {
          const std::uint16_t counts = z[v * 640 + u];
          if (u < band_px) {
            ASSERT_EQ(counts, 0) << u;
            continue;
          }
          ASSERT_NE(counts, 0) << u << " " << v;
          const double error_m = counts * 1e-3 - distance_m;
          sum += error_m;
          sum_sq += error_m * error_m;
          ++n;
        }
      }
    }
    const double mean = sum / static_cast<double>(n);
    const double sigma = std::sqrt(sum_sq / static_cast<double>(n) - mean * mean);
    const double expected = sigma_formula_m(e, distance_m);
    EXPECT_NEAR(sigma, expected, 0.15 * expected) << distance_m;
    EXPECT_NEAR(mean, 0.0, 0.05 * expected);
  }
}

// Share of valid pixels in one frame of a plane at distance_m.
double valid_fraction(double distance_m, double albedo) {
  const StaticTrajectory vehicle({0.0, 0.0, 0.0}, Eigen::Quaterniond::Identity());
  const PlaneWorld wall(Eigen::Vector3d::UnitX(), distance_m, albedo);
  D435iEmulatorConfig c = scene_config(wall, vehicle, 424, 240);
  c.scene->left_band = false;
  D435iEmulator e(c);
  DepthReader reader(e);
  std::size_t valid = 0;
  const std::vector<std::uint16_t> z = reader.next();
  for (const std::uint16_t counts : z) valid += counts != 0 ? 1 : 0;
  return static_cast<double>(valid) / static_cast<double>(z.size());
}

TEST(D435iScene, InvalidTooNearTooFarAndDarkFarAway) {
  EXPECT_EQ(valid_fraction(0.25, 0.5), 0.0);   // < 0.3 m
  EXPECT_EQ(valid_fraction(0.35, 0.5), 1.0);
  EXPECT_EQ(valid_fraction(10.5, 0.9), 0.0);   // > 10 m
  EXPECT_EQ(valid_fraction(9.5, 0.9), 1.0);
  EXPECT_EQ(valid_fraction(9.0, 0.1), 0.0);    // 0.1 < 0.0015 · 81
  EXPECT_EQ(valid_fraction(7.0, 0.1), 1.0);    // 0.1 > 0.0015 · 49
  EXPECT_EQ(valid_fraction(2.0, 0.004), 0.0);  // very dark even near
}

// A wall 3 m ahead with a panel 2 m ahead covering the left half (body y > 0).
class StepWorld final : public world::World {
 public:
  std::optional<world::RayHit> raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m) const override {
    if (d.x() <= 0.0) return std::nullopt;
    double t = (2.0 - o.x()) / d.x();
    if (o.y() + t * d.y() < 0.0) t = (3.0 - o.x()) / d.x();
    if (t > max_range_m) return std::nullopt;
    return world::RayHit{t, -Eigen::Vector3d::UnitX(), 0.5, world::Material::unknown};
  }
  bool inside_free_space(const Eigen::Vector3d& p) const override { return p.x() < 2.0; }
  std::optional<double> ground_height_m(double, double) const override { return std::nullopt; }
};

TEST(D435iScene, TheFartherSideOfADepthJumpIsInvalid) {
  const StepWorld world;
  const StaticTrajectory vehicle({0.0, 0.0, 0.0}, Eigen::Quaterniond::Identity());
  D435iEmulator e(scene_config(world, vehicle));
  DepthReader reader(e);
  const std::vector<std::uint16_t> z = reader.next();
  const std::span<const float> truth = e.last_truth_depth_m();
  for (std::size_t v = 0; v < 480; v += 37) {
    std::size_t boundary = 0;  // the first column on the 3 m side
    while (boundary < 640 && truth[v * 640 + boundary] < 2.5f) ++boundary;
    ASSERT_GT(boundary, 100u);
    ASSERT_LT(boundary, 540u);
    EXPECT_EQ(z[v * 640 + boundary], 0);          // far side at the jump
    EXPECT_NE(z[v * 640 + boundary - 1], 0);      // near side kept
    EXPECT_NE(z[v * 640 + boundary + 1], 0);
  }
}

TEST(D435iScene, IntegratedImuTruthReproducesTheTrajectory) {
  const HarmonicTrajectory flight(HarmonicMotion{});
  const PlaneWorld nothing(Eigen::Vector3d::UnitX(), 1e6, 0.5);
  D435iEmulatorConfig c = scene_config(nothing, flight);
  c.scene->imu_mount.p_body_sensor_m = {0.08, -0.03, 0.02};
  c.scene->imu_mount.time_offset_s = 0.004;
  const D435iEmulator e(c);
  const SensorMount& mount = c.scene->imu_mount;
  const Eigen::Vector3d g(0.0, 0.0, -9.80665);
  const double t0 = 5.0, t1 = 35.0, h = 1e-3;
  const Eigen::Isometry3d T0 = T_world_sensor(flight, mount, t0);
  Eigen::Matrix3d R = T0.linear();
  Eigen::Vector3d p = T0.translation(), v = v_world_sensor_m_s(flight, mount, t0);
  const auto at = [&](double t_s) { return e.imu_truth(Timestamp::from_seconds(t_s)); };
  ImuTruth now = at(t0);
  for (double t = t0; t < t1 - 0.5 * h; t += h) {
    const ImuTruth mid = at(t + 0.5 * h), next = at(t + h);
    const Eigen::Vector3d a0 = R * now.accel_body_m_s2 + g;
    // Attitude by Simpson's rule on the rate (third-order), then the specific force at the ends.
    const Eigen::Vector3d theta = h / 6.0 * (now.gyro_body_rad_s + 4.0 * mid.gyro_body_rad_s + next.gyro_body_rad_s);
    const Eigen::Matrix3d R_mid = R * Eigen::AngleAxisd(0.5 * h * mid.gyro_body_rad_s.norm(),
                                                        mid.gyro_body_rad_s.normalized()).toRotationMatrix();
    const Eigen::Matrix3d R_next = R * Eigen::AngleAxisd(theta.norm(), theta.normalized()).toRotationMatrix();
    const Eigen::Vector3d a_mid = R_mid * mid.accel_body_m_s2 + g, a1 = R_next * next.accel_body_m_s2 + g;
    p += h * v + h * h / 6.0 * (a0 + 2.0 * a_mid);
    v += h / 6.0 * (a0 + 4.0 * a_mid + a1);
    R = R_next;
    now = next;
  }
  const Eigen::Isometry3d T1 = T_world_sensor(flight, mount, t1);
  EXPECT_LT((p - T1.translation()).norm(), 0.01);
  EXPECT_LT((v - v_world_sensor_m_s(flight, mount, t1)).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(R.transpose() * T1.linear()).angle(), 1e-4);
  // The harmonic flight moves tens of metres meanwhile.
  EXPECT_GT((T1.translation() - T0.translation()).norm(), 5.0);
}

class Reports final : public hal::soft::HidReportSink {
 public:
  void report(std::span<const std::uint8_t> b, Timestamp t) override {
    if (count < kMax) items[count++] = {b[0], t, {read(b, 10), read(b, 12), read(b, 14)}};
  }
  static double read(std::span<const std::uint8_t> b, std::size_t at) {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8)));
  }
  struct Item {
    std::uint8_t id;
    Timestamp t;
    Eigen::Vector3d counts;
  };
  static constexpr std::size_t kMax = 4096;
  std::array<Item, kMax> items{};
  std::size_t count = 0;
};

TEST(D435iScene, HidReportsCarryTheMountsTruth) {
  const HarmonicTrajectory flight(HarmonicMotion{});
  const PlaneWorld nothing(Eigen::Vector3d::UnitX(), 1e6, 0.5);
  D435iEmulatorConfig c = scene_config(nothing, flight);
  c.accel_noise = c.gyro_noise = 0.0;
  c.gyro_bias = {};
  c.scene->imu_mount.p_body_sensor_m = {0.02, 0.03, 0.0};
  D435iEmulator e(c);
  const std::uint8_t accel_on[9] = {1, 0, 0, 2, 0, 0x4D, 0x01, 0, 0};  // 333: 250 Hz
  const std::uint8_t gyro_on[9] = {2, 0, 0, 2, 0, 0xFA, 0x00, 0, 0};   // 250: 400 Hz
  ASSERT_TRUE(e.set_feature(accel_on, Timestamp::from_seconds(2.0)).ok());
  ASSERT_TRUE(e.set_feature(gyro_on, Timestamp::from_seconds(2.0)).ok());
  auto reports = std::make_unique<Reports>();
  for (double t_s = 2.1; t_s < 4.05; t_s += 0.1) e.produce_reports(Timestamp::from_seconds(t_s), *reports);
  ASSERT_GT(reports->count, 1200u);
  const Eigen::Vector3d align(-1.0, 1.0, -1.0);  // IMU axes from the depth frame's
  const double accel_lsb = 0.001 * 9.80665, gyro_lsb = 0.1 * 3.14159265358979323846 / 180.0;
  for (std::size_t i = 0; i < reports->count; ++i) {
    const Reports::Item& r = reports->items[i];
    const ImuTruth truth = e.imu_truth(r.t);
    const bool accel = r.id == 1;
    const Eigen::Vector3d measured = (accel ? accel_lsb : gyro_lsb) * r.counts.cwiseProduct(align);
    const Eigen::Vector3d expected = accel ? truth.accel_body_m_s2 : truth.gyro_body_rad_s;
    EXPECT_LT((measured - expected).cwiseAbs().maxCoeff(), 0.51 * (accel ? accel_lsb : gyro_lsb));
  }
}

TEST(D435iScene, MineFramesRepeatBitForBitWithoutAllocating) {
  const auto mine = std::move(world::MineWorld::create({}, 1)).value();
  auto flight = roadway_flight(mine->centreline_waypoints(), 2.0, 1.0);
  ASSERT_TRUE(flight.ok());
  const D435iEmulatorConfig c = scene_config(*mine, flight.value(), 424, 240);
  D435iEmulator a(c), b(c);
  DepthReader ra(a), rb(b);
  ra.now = rb.now = Timestamp::from_seconds(30.0);
  const std::vector<std::uint16_t> fa = ra.next(), fb = rb.next();
  ASSERT_FALSE(fa.empty());
  EXPECT_EQ(fa, fb);
  std::size_t valid = 0;
  for (const std::uint16_t z : fa) valid += z != 0 ? 1 : 0;
  EXPECT_GT(valid, fa.size() / 2);  // the roadway fills the view
  // Steady state: frames and IMU reports, allocation-free.
  const std::uint8_t gyro_on[9] = {2, 0, 0, 2, 0, 0xFA, 0x00, 0, 0};
  ASSERT_TRUE(a.set_feature(gyro_on, ra.now).ok());
  auto reports = std::make_unique<Reports>();
  const std::uint64_t frames_before = a.frames_sent();
  {
    core::ScopedAllocationFreeze freeze;
    for (int i = 0; i < 100; ++i) {
      ra.now += Duration::milliseconds(5);
      (void)a.bulk(D435iEmulator::kDepthEndpoint, ra.buffer, ra.now);
      reports->count = 0;
      a.produce_reports(ra.now, *reports);
    }
    EXPECT_EQ(freeze.allocations(), 0u);
  }
  EXPECT_GE(a.frames_sent() - frames_before, 14u);
}

}  // namespace
}  // namespace strata::sim

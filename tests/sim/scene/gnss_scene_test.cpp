// The u-blox emulator in scene mode: NAV-PVT decoded here against the antenna's truth on a trajectory,
// standard and RTK noise, the local frame's geodetic origin, outages, determinism, allocations.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "scene_helpers.hpp"
#include "strata/core/alloc_guard.hpp"
#include "strata/sim/ubx_gnss_emulator.hpp"

namespace strata::sim {
namespace {

using core::Duration;
using core::Timestamp;
using testing::StaticTrajectory;
constexpr double kPi = 3.14159265358979323846;

struct Epoch {
  Timestamp t;
  int fix_type;
  double lat_deg, lon_deg, height_m;
  Eigen::Vector3d v_enu_m_s;
};

class Capture final : public hal::soft::SerialTxSink {
 public:
  Capture() { bytes.reserve(1 << 21); }
  std::size_t send(std::span<const std::uint8_t> b, Timestamp t) override {
    if (bytes.size() + b.size() > bytes.capacity()) return 0;
    bytes.insert(bytes.end(), b.begin(), b.end());
    if (times.size() < times.capacity()) times.push_back(t);
    return b.size();
  }
  std::vector<std::uint8_t> bytes;
  std::vector<Timestamp> times = [] {
    std::vector<Timestamp> v;
    v.reserve(1 << 15);
    return v;
  }();
};

std::int32_t i32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                                   (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24));
}

std::vector<Epoch> decode(const Capture& c) {
  std::vector<Epoch> out;
  for (std::size_t i = 0, k = 0; i + 100 <= c.bytes.size(); i += 100, ++k) {
    const std::uint8_t* p = c.bytes.data() + i + 6;
    out.push_back({c.times[k], p[20], i32(p + 28) * 1e-7, i32(p + 24) * 1e-7, i32(p + 32) * 1e-3,
                   Eigen::Vector3d(i32(p + 52), i32(p + 48), -i32(p + 56)) * 1e-3});
  }
  return out;
}

// Metres east, north, up of (lat, lon, h) from the reference, by the local radii (good to 1e-3 of the
// difference over a few hundred metres).
Eigen::Vector3d enu_difference_m(const Epoch& e, double lat_deg, double lon_deg, double h_m) {
  const double lat = lat_deg * kPi / 180.0, e2 = 6.69437999014e-3;
  const double w = std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  const double m = 6378137.0 * (1.0 - e2) / (w * w * w), n = 6378137.0 / w;
  return {(e.lon_deg - lon_deg) * kPi / 180.0 * n * std::cos(lat), (e.lat_deg - lat_deg) * kPi / 180.0 * m,
          e.height_m - h_m};
}

GnssEmulatorConfig scene_config(const Trajectory& t, GnssQuality quality) {
  GnssEmulatorConfig c;
  c.quality = quality;
  c.scene = GnssScene{&t, {}};
  c.scene->antenna_mount.p_body_sensor_m = {-0.1, 0.05, 0.3};
  return c;
}

TEST(GnssScene, TheLocalFramesOriginIsTheConfiguredPosition) {
  const StaticTrajectory at_origin({0.0, 0.0, 0.0}, Eigen::Quaterniond::Identity());
  GnssEmulatorConfig c;
  c.scene = GnssScene{&at_origin, {}};
  const UbxGnssEmulator e(c);
  double lat = 0, lon = 0, h = 0;
  e.truth_at(Timestamp::from_seconds(3.0), lat, lon, h);
  EXPECT_NEAR(lat, c.latitude_deg, 1e-12);
  EXPECT_NEAR(lon, c.longitude_deg, 1e-12);
  EXPECT_NEAR(h, c.height_ellipsoid_m, 1e-6);
  // 1 km north and 500 m east of the origin, 50 m up: by the local radii to 1e-4 of the distance.
  e.enu_to_geodetic({500.0, 1000.0, 50.0}, lat, lon, h);
  const Eigen::Vector3d d = enu_difference_m({Timestamp{}, 3, lat, lon, h, {}}, c.latitude_deg, c.longitude_deg,
                                             c.height_ellipsoid_m);
  EXPECT_NEAR(d.x(), 500.0, 0.12);
  EXPECT_NEAR(d.y(), 1000.0, 0.12);
  // The tangent plane rises above the ellipsoid: the Earth curves away under it.
  EXPECT_NEAR(d.z(), 50.0 + (500.0 * 500.0 + 1000.0 * 1000.0) / (2.0 * 6.371e6), 0.02);
}

TEST(GnssScene, RtkPositionsAreTheAntennasWithinCentimetres) {
  const HarmonicTrajectory flight(HarmonicMotion{});
  const GnssEmulatorConfig c = scene_config(flight, GnssQuality::rtk_fixed);
  UbxGnssEmulator e(c);
  Capture line;
  e.produce(Timestamp::from_seconds(110.0), line);
  const std::vector<Epoch> epochs = decode(line);
  ASSERT_GT(epochs.size(), 540u);
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  for (const Epoch& ep : epochs) {
    // The truth: the lever arm turned by the body's attitude.
    const TrajectoryPoint p = flight.at(ep.t.to_seconds());
    const Eigen::Vector3d antenna = p.p_world_body_m + p.q_world_body * c.scene->antenna_mount.p_body_sensor_m;
    EXPECT_LT((e.truth_enu_m(ep.t) - antenna).norm(), 1e-12);
    double lat = 0, lon = 0, h = 0;
    e.truth_at(ep.t, lat, lon, h);
    const Eigen::Vector3d error = enu_difference_m(ep, lat, lon, h);
    sum_sq += error.cwiseProduct(error);
    EXPECT_EQ(ep.fix_type, 3);
    const Eigen::Vector3d v = e.truth_velocity_enu_m_s(ep.t);
    EXPECT_LT((ep.v_enu_m_s - v).cwiseAbs().maxCoeff(), 0.6e-3);
  }
  const Eigen::Vector3d rms = (sum_sq / static_cast<double>(epochs.size())).cwiseSqrt();
  EXPECT_NEAR(rms.x(), 0.01, 0.0025);
  EXPECT_NEAR(rms.y(), 0.01, 0.0025);
  EXPECT_NEAR(rms.z(), 0.02, 0.005);
  // The flight moves tens of metres: the positions follow it, not the origin.
  EXPECT_GT(e.truth_enu_m(Timestamp::from_seconds(5.0)).norm(), 5.0);
}

TEST(GnssScene, StandardPositionsStayWithinTheirMetreLevelNoiseAndOutagesHaveNoFix) {
  const HarmonicTrajectory flight(HarmonicMotion{});
  GnssEmulatorConfig c = scene_config(flight, GnssQuality::standard);
  (void)c.outages.push_back({Timestamp::from_seconds(50.0), Timestamp::from_seconds(60.0)});
  UbxGnssEmulator e(c);
  Capture line;
  e.produce(Timestamp::from_seconds(119.0), line);
  double sum_sq_h = 0.0;
  int fixes = 0, no_fix = 0;
  for (const Epoch& ep : decode(line)) {
    if (ep.t >= Timestamp::from_seconds(50.0) && ep.t < Timestamp::from_seconds(60.0)) {
      EXPECT_EQ(ep.fix_type, 0);
      ++no_fix;
      continue;
    }
    double lat = 0, lon = 0, h = 0;
    e.truth_at(ep.t, lat, lon, h);
    const Eigen::Vector3d error = enu_difference_m(ep, lat, lon, h);
    EXPECT_LT(error.head<2>().norm(), 5.0);  // 1 m per axis
    EXPECT_LT(std::abs(error.z()), 8.0);     // 2 m
    sum_sq_h += error.head<2>().squaredNorm();
    ++fixes;
  }
  EXPECT_EQ(no_fix, 50);
  const double rms_h = std::sqrt(sum_sq_h / fixes);
  EXPECT_GT(rms_h, 0.2);  // correlated over 60 s: two minutes show a fraction of the 1.4 m
  EXPECT_LT(rms_h, 3.0);
}

TEST(GnssScene, SameSeedSameBytesWithoutAllocating) {
  const HarmonicTrajectory flight(HarmonicMotion{});
  const GnssEmulatorConfig c = scene_config(flight, GnssQuality::rtk_fixed);
  UbxGnssEmulator a(c), b(c);
  Capture la, lb;
  a.produce(Timestamp::from_seconds(20.0), la);
  b.produce(Timestamp::from_seconds(20.0), lb);
  EXPECT_EQ(la.bytes, lb.bytes);
  core::ScopedAllocationFreeze freeze;
  for (int i = 1; i <= 100; ++i) a.produce(Timestamp::from_seconds(20.0 + 0.1 * i), la);
  EXPECT_EQ(freeze.allocations(), 0u);
  EXPECT_EQ(a.epochs_sent(), 151u);
}

}  // namespace
}  // namespace strata::sim

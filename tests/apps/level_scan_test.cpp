// LevelScan: a revolution in a corridor 3.5 m wide, from a vehicle that moves and pitches during it,
// comes out as the corridor seen from the body's pose at the revolution's end: walls straight at
// ±1.75 m, the beams that met the floor dropped.
#include "strata/apps/navigation/level_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace strata::apps {
namespace {

constexpr double kHalfWidth_m = 1.75, kLidarHeight_m = 2.0;

// The body at time t: moving along +x at 1 m/s, pitched by pitch_rad (nose down), 2 m above the floor.
Eigen::Isometry3d body_at(double t_s, double pitch_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(t_s, 0.0, kLidarHeight_m);
  return T;
}

// The range a beam at clockwise device angle theta meets: walls at y = ±1.75, floor z = 0, roof z = 4.
float range_of(const Eigen::Isometry3d& T_world_lidar, double theta_rad) {
  const Eigen::Vector3d o = T_world_lidar.translation();
  const Eigen::Vector3d d = T_world_lidar.linear() * Eigen::Vector3d(std::cos(theta_rad), -std::sin(theta_rad), 0.0);
  double s = std::numeric_limits<double>::infinity();
  if (d.y() > 1e-9) s = std::min(s, (kHalfWidth_m - o.y()) / d.y());
  if (d.y() < -1e-9) s = std::min(s, (-kHalfWidth_m - o.y()) / d.y());
  if (d.z() < -1e-9) s = std::min(s, -o.z() / d.z());
  if (d.z() > 1e-9) s = std::min(s, (4.0 - o.z()) / d.z());
  return s <= 12.0 ? static_cast<float>(s) : std::numeric_limits<float>::infinity();
}

TEST(LevelScan, DeskewsAndLevelsARevolutionAndDropsFloorHits) {
  constexpr int kBeams = 800;
  constexpr double kPitch_rad = 10.0 * std::numbers::pi / 180.0, kRevolution_s = 0.1;
  std::vector<float> ranges(kBeams);
  const double increment = 2.0 * std::numbers::pi / kBeams;
  for (int i = 0; i < kBeams; ++i) {
    ranges[static_cast<std::size_t>(i)] = range_of(body_at(kRevolution_s * i / (kBeams - 1), kPitch_rad), increment * i);
  }
  RevolutionView rev;
  rev.t0 = core::Timestamp{0};
  rev.angle_min_rad = 0.0;
  rev.angle_increment_rad = increment;
  rev.time_increment_s = kRevolution_s / (kBeams - 1);
  rev.ranges_m = ranges;
  LevelScan level(Eigen::Isometry3d::Identity(), 12.0, 0.5);
  ASSERT_TRUE(level.build(rev, [&](core::Timestamp t, Eigen::Isometry3d& T) {
    T = body_at(t.to_seconds(), kPitch_rad);
    return true;
  }));
  EXPECT_EQ(level.counts().returns, static_cast<std::uint64_t>(kBeams));
  EXPECT_GT(level.counts().off_level, 0u);  // fore and aft the pitched beams meet floor and roof
  std::size_t on_walls = 0;
  for (std::size_t k = 0; k < kLevelScanBins; ++k) {
    const double r = static_cast<double>(level.ranges_m()[k]);
    if (!std::isfinite(r)) continue;
    const double a = LevelScan::angle_min_rad() + LevelScan::angle_increment_rad() * static_cast<double>(k);
    // In the level frame at the end the walls are at |y| = 1.75 m, whatever the pitch and motion.
    EXPECT_NEAR(std::abs(r * std::sin(a)), kHalfWidth_m, 0.02) << "bearing " << a;
    ++on_walls;
  }
  EXPECT_GT(on_walls, 300u);
}

}  // namespace
}  // namespace strata::apps

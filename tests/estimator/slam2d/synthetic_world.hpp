#pragma once
// A planar test world of wall segments, a laser ray-caster over it and a loop trajectory with drifting
// odometry, for the 2D SLAM tests.
#include "strata/estimator/slam2d/laser_scan.hpp"
#include "strata/estimator/slam2d/pose2d.hpp"

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <vector>

namespace strata::estimator::slam2d::test {

struct Segment {
  Eigen::Vector2d a, b;
};

// A rectangular ring corridor (outer 24 x 16 m, 3 m wide) with pillars and alcoves, so that scans are
// distinctive along it.
inline std::vector<Segment> ring_corridor() {
  std::vector<Segment> w;
  auto box = [&w](double x0, double y0, double x1, double y1) {
    w.push_back({{x0, y0}, {x1, y0}});
    w.push_back({{x1, y0}, {x1, y1}});
    w.push_back({{x1, y1}, {x0, y1}});
    w.push_back({{x0, y1}, {x0, y0}});
  };
  box(-12.0, -8.0, 12.0, 8.0);  // outer wall
  box(-9.0, -5.0, 9.0, 5.0);    // inner block
  box(-6.0, -7.2, -5.4, -6.6);  // pillars
  box(3.0, 6.4, 3.8, 7.2);
  box(10.2, -2.0, 10.8, -1.2);
  box(-11.0, 2.5, -10.4, 3.5);
  w.push_back({{0.0, -8.0}, {0.0, -6.8}});  // a short wall sticking out
  w.push_back({{-3.0, 8.0}, {-2.0, 6.9}});  // a slanted one
  return w;
}

inline double cast_ray(const std::vector<Segment>& world, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : world) {
    const Eigen::Vector2d e = s.b - s.a;
    const double denom = dir.x() * e.y() - dir.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;
    const Eigen::Vector2d d = s.a - origin;
    const double t = (d.x() * e.y() - d.y() * e.x()) / denom;
    const double u = (d.x() * dir.y() - d.y() * dir.x()) / denom;
    if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

// A scan from T_world_laser: `beams` over 360 degrees less one step, no-returns at range_max.
struct SyntheticScan {
  std::vector<float> ranges_m;
  LaserScanView view(double time_s) const {
    LaserScanView v;
    v.time_s = time_s;
    v.angle_min_rad = -3.14159265F;
    v.angle_increment_rad = 2.0F * 3.14159265F / static_cast<float>(ranges_m.size());
    v.range_min_m = 0.1F;
    v.range_max_m = 30.0F;
    v.ranges_m = ranges_m;
    return v;
  }
};

inline SyntheticScan scan_world(const std::vector<Segment>& world, const Pose2d& T_world_laser, int beams,
                                double noise_m, unsigned& rng) {
  SyntheticScan s;
  s.ranges_m.resize(static_cast<std::size_t>(beams));
  for (int i = 0; i < beams; ++i) {
    const double a = T_world_laser.yaw_rad - 3.14159265 + i * 2.0 * 3.14159265 / beams;
    double r = cast_ray(world, T_world_laser.translation(), {std::cos(a), std::sin(a)});
    rng = rng * 1664525U + 1013904223U;  // deterministic noise, uniform in +-noise_m
    r += noise_m * (2.0 * static_cast<double>(rng >> 8) / static_cast<double>(1U << 24) - 1.0);
    s.ranges_m[static_cast<std::size_t>(i)] = std::isfinite(r) && r < 30.0 ? static_cast<float>(r) : 30.0F;
  }
  return s;
}

// The centre line of the ring corridor, driven counter-clockwise from (0, -6.5): position and heading at
// arc length s (periodic, 72 m a lap; corners are quarter circles of 1.5 m radius).
inline Pose2d ring_pose(double s_m) {
  const double kPi = 3.14159265358979323846;
  const double r = 1.5;
  const double hx = 10.5 - r, hy = 6.5 - r;  // straight half-lengths
  const double straight_x = 2 * hx, straight_y = 2 * hy, arc = kPi * r / 2;
  const double lap = 2 * straight_x + 2 * straight_y + 4 * arc;
  double s = std::fmod(s_m, lap);
  if (s < 0) s += lap;
  // Segments in order: bottom (half from x = 0), corner, right, corner, top, corner, left, corner, bottom half.
  auto corner = [&](double cx, double cy, double start_yaw, double t) {
    const double yaw = start_yaw + t / r;
    return Pose2d{cx + r * std::sin(yaw), cy - r * std::cos(yaw), wrap_angle_rad(yaw)};
  };
  if (s < hx) return {s, -6.5, 0.0};
  s -= hx;
  if (s < arc) return corner(hx, -hy, 0.0, s);
  s -= arc;
  if (s < straight_y) return {10.5, -hy + s, kPi / 2};
  s -= straight_y;
  if (s < arc) return corner(hx, hy, kPi / 2, s);
  s -= arc;
  if (s < straight_x) return {hx - s, 6.5, kPi};
  s -= straight_x;
  if (s < arc) return corner(-hx, hy, kPi, s);
  s -= arc;
  if (s < straight_y) return {-10.5, hy - s, -kPi / 2};
  s -= straight_y;
  if (s < arc) return corner(-hx, -hy, -kPi / 2, s);
  s -= arc;
  return {-hx + s, -6.5, 0.0};
}

}  // namespace strata::estimator::slam2d::test

#pragma once
// A textured ground for the survey tests, rendered into posed views: the height is a function of world
// (x, y), the grey value a smooth value noise of (x, y) (lattices of 0.6 m and 0.23 m, so a 7 x 7 patch
// at 12 cm a pixel sees structure, and nothing repeats within a search range). Each pixel averages
// 2 x 2 rays cut with the surface by fixed-point iteration on the height, so views at other positions
// and headings see the same texture without aliasing of their own.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

#include <Eigen/Geometry>

#include "strata/estimator/survey/posed_view.hpp"

namespace strata::estimator::survey::testing {

using HeightField = std::function<double(double, double)>;

inline double lattice_value(std::int64_t i, std::int64_t j, std::uint64_t salt) {
  std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^ salt;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

inline double value_noise(double x, double y, double cell_m, std::uint64_t salt) {
  const double u = x / cell_m, v = y / cell_m;
  const double fu = std::floor(u), fv = std::floor(v);
  const auto i = static_cast<std::int64_t>(fu), j = static_cast<std::int64_t>(fv);
  const double a = u - fu, b = v - fv;
  const double sa = a * a * (3.0 - 2.0 * a), sb = b * b * (3.0 - 2.0 * b);
  const double top = (1.0 - sa) * lattice_value(i, j, salt) + sa * lattice_value(i + 1, j, salt);
  const double bottom = (1.0 - sa) * lattice_value(i, j + 1, salt) + sa * lattice_value(i + 1, j + 1, salt);
  return (1.0 - sb) * top + sb * bottom;
}

inline double ground_grey(double x, double y) {
  return 30.0 + 150.0 * value_noise(x, y, 0.6, 1) + 70.0 * value_noise(x, y, 0.23, 2);
}

inline const HeightField& flat_ground() {
  static const HeightField h = [](double, double) { return 0.0; };
  return h;
}

// Rolling terrain: 2 m of relief over about 40 m.
inline const HeightField& rolling_ground() {
  static const HeightField h = [](double x, double y) { return 2.0 * std::sin(0.15 * x) * std::cos(0.11 * y + 0.4); };
  return h;
}

// A camera at `position` looking straight down with image x east, turned by yaw_deg about the vertical
// (counter-clockwise) and then tilted by roll_deg about its own x axis.
inline Eigen::Isometry3d nadir_pose(const Eigen::Vector3d& position, double yaw_deg, double roll_deg = 0.0) {
  Eigen::Matrix3d down;  // camera x east, y south, z down
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const double yaw = yaw_deg * std::numbers::pi / 180.0, roll = roll_deg * std::numbers::pi / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * down *
               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = position;
  return T;
}

inline SurveyCamera test_camera() {
  SurveyCamera c;
  c.width_px = 320;
  c.height_px = 240;
  c.f_px = 400.0;
  c.cx_px = 161.3;
  c.cy_px = 118.7;
  c.k1 = -0.03;
  c.k2 = 0.004;
  return c;
}

// Where a ray meets the surface (fixed point on the height; slopes here are well below 1).
inline Eigen::Vector3d cut_surface(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                   const HeightField& height) {
  double range = (height(origin.x(), origin.y()) - origin.z()) / direction.z();
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d p = origin + range * direction;
    const double next = (height(p.x(), p.y()) - origin.z()) / direction.z();
    const bool converged = std::fabs(next - range) < 1e-9;
    range = next;
    if (converged) break;
  }
  return origin + range * direction;
}

inline Eigen::Vector3d pixel_ray(const SurveyCamera& camera, const Eigen::Isometry3d& T_world_camera,
                                 const Eigen::Vector2d& px) {
  const Eigen::Vector2d xy = camera.undistort(px);
  return (T_world_camera.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)).normalized();
}

inline Image8 render(const SurveyCamera& camera, const Eigen::Isometry3d& T_world_camera, const HeightField& height) {
  Image8 image;
  image.width = camera.width_px;
  image.height = camera.height_px;
  image.channels = 1;
  image.pixels.resize(static_cast<std::size_t>(image.width * image.height));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      double sum = 0.0;
      for (int s = 0; s < 4; ++s) {
        const Eigen::Vector2d px(x - 0.25 + 0.5 * (s % 2), y - 0.25 + 0.5 * (s / 2));
        const Eigen::Vector3d p = cut_surface(T_world_camera.translation(), pixel_ray(camera, T_world_camera, px), height);
        sum += ground_grey(p.x(), p.y());
      }
      image.pixels[static_cast<std::size_t>(y * image.width + x)] =
          static_cast<std::uint8_t>(std::clamp(std::lround(0.25 * sum), 0l, 255l));
    }
  return image;
}

}  // namespace strata::estimator::survey::testing

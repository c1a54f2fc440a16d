#include "strata/sim/room.hpp"

#include <cmath>
#include <limits>

namespace strata::sim {

namespace {
bool inside(const Box2d& b, double x, double y) {
  return x > b.min_x_m && x < b.max_x_m && y > b.min_y_m && y < b.max_y_m;
}

// Slab method: entry distance of the ray into the box, when it hits it ahead.
std::optional<double> ray_entry(const Box2d& b, double x, double y, double dx, double dy) {
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  const double origin[2] = {x, y};
  const double dir[2] = {dx, dy};
  const double lo[2] = {b.min_x_m, b.min_y_m};
  const double hi[2] = {b.max_x_m, b.max_y_m};
  for (int a = 0; a < 2; ++a) {
    if (std::fabs(dir[a]) < 1e-12) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return std::nullopt;
      continue;
    }
    double t1 = (lo[a] - origin[a]) / dir[a];
    double t2 = (hi[a] - origin[a]) / dir[a];
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::fmax(t_near, t1);
    t_far = std::fmin(t_far, t2);
  }
  if (t_near > t_far || t_near < 0) return std::nullopt;
  return t_near;
}

// Exit distance of a ray that starts inside the box.
double ray_exit(const Box2d& b, double x, double y, double dx, double dy) {
  double t = std::numeric_limits<double>::infinity();
  if (dx > 1e-12) t = std::fmin(t, (b.max_x_m - x) / dx);
  if (dx < -1e-12) t = std::fmin(t, (b.min_x_m - x) / dx);
  if (dy > 1e-12) t = std::fmin(t, (b.max_y_m - y) / dy);
  if (dy < -1e-12) t = std::fmin(t, (b.min_y_m - y) / dy);
  return t;
}
}  // namespace

std::optional<double> Room::range_m(double x_m, double y_m, double bearing_rad) const {
  if (!inside(walls, x_m, y_m) || inside(pillar, x_m, y_m)) return std::nullopt;
  const double dx = std::cos(bearing_rad);
  const double dy = std::sin(bearing_rad);
  double range = ray_exit(walls, x_m, y_m, dx, dy);
  if (const auto hit = ray_entry(pillar, x_m, y_m, dx, dy)) range = std::fmin(range, *hit);
  return range;
}

}  // namespace strata::sim

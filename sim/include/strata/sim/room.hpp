#pragma once
// A fixed rectangular room with one square pillar, for ray-cast range sensors. World frame: x along
// the room's length, y along its width, z up; yaw counter-clockwise from +x.
#include <optional>

namespace strata::sim {

struct Pose2d {
  double x_m = 0;
  double y_m = 0;
  double yaw_rad = 0;
};

struct Box2d {
  double min_x_m, min_y_m, max_x_m, max_y_m;
};

struct Room {
  Box2d walls{0.0, 0.0, 8.0, 5.0};   // 8 m x 5 m
  Box2d pillar{5.3, 2.8, 5.7, 3.2};  // 0.4 m square

  // Distance from (x, y) along the world direction `bearing_rad` to the first wall or pillar face;
  // nullopt when the origin is outside the room or inside the pillar.
  std::optional<double> range_m(double x_m, double y_m, double bearing_rad) const;
};

}  // namespace strata::sim

#pragma once
// Where a vertical (block_verticals.hpp) meets the map's DSM, in the map frame. The map frame's x and
// y of a point on the vertical depend a little on its height (the vertical tilts by d/R away from the
// anchor: 1.6 cm per 100 m of height at 1 km), so the point is found by fixed-point iteration on the
// ellipsoidal height, starting from a guess (the neighbouring pixel's height). It stops once a
// further step would move the point by less than 0.01 mm horizontally: a height error moves it by
// that error times the vertical's tilt, so the neighbour's guess is nearly always close enough.
#include <cmath>
#include <limits>

#include "block_verticals.hpp"
#include "map_sampler.hpp"

namespace strata::mapper::exporting {

struct SurfacePoint {
  double x_m = 0.0, y_m = 0.0;
  double z_m = std::numeric_limits<double>::quiet_NaN();        // map frame DSM height; NaN: no DSM there (x, y then at the guessed height)
  double height_m = std::numeric_limits<double>::quiet_NaN(); // the same point's WGS84 ellipsoidal height
};

inline SurfacePoint surface_point(const Vertical& vertical, MapSampler& sampler, double height_guess_m) {
  // Two iterations leave an error of (height change) * d / R, far below a millimetre for any map.
  constexpr int kIterations = 2;
  constexpr double kConverged_m = 1e-5;  // horizontally: under the verticals' interpolation error
  // |up_x| + |up_y| bounds the tilt (the horizontal move per metre of height) without a hypot call.
  const double tilt = std::fabs(vertical.up[0]) + std::fabs(vertical.up[1]);
  SurfacePoint p;
  double guess = height_guess_m;
  for (int n = 0; n < kIterations; ++n) {
    p.x_m = vertical.base_m[0] + guess * vertical.up[0];
    p.y_m = vertical.base_m[1] + guess * vertical.up[1];
    const double z_on_vertical = vertical.base_m[2] + guess * vertical.up[2];
    p.z_m = sampler.height_m(p.x_m, p.y_m);
    if (std::isnan(p.z_m)) return p;
    // (x, y, z_m) lies (z_m - z_on_vertical) along the map's z axis from the vertical's point at the
    // guess; that axis is within d/R of the normal, so the height changes by that times up_z, to
    // within offset^2 (d/R)^2 / R (1e-9 m for 100 m at 10 km).
    p.height_m = guess + (p.z_m - z_on_vertical) * vertical.up[2];
    if (std::fabs(p.height_m - guess) * tilt < kConverged_m) break;
    guess = p.height_m;
  }
  return p;
}

}  // namespace strata::mapper::exporting

#pragma once
// Where the vertical through a geodetic latitude/longitude meets the map's DSM, in the map frame. The
// map frame's x and y of a point depend a little on its height (the local vertical tilts by d/R away
// from the anchor: 1.6 cm per 100 m of height at 1 km), so the point is found by fixed-point
// iteration on the ellipsoidal height, starting from a guess (the neighbouring pixel's height).
#include <cmath>
#include <limits>

#include "map_projection.hpp"
#include "map_sampler.hpp"

namespace strata::mapper::exporting {

struct SurfacePoint {
  double x_m = 0.0, y_m = 0.0;
  double z_m = std::numeric_limits<double>::quiet_NaN();        // map frame DSM height; NaN: no DSM there (x, y then at the guessed height)
  double height_m = std::numeric_limits<double>::quiet_NaN(); // the same point's WGS84 ellipsoidal height (LocalCartesian::Reverse)
};

inline SurfacePoint surface_point(const MapProjection& projection, MapSampler& sampler, double latitude_deg, double longitude_deg,
                                  double height_guess_m) {
  // Two iterations leave an error of (height change) * d / R, far below a millimetre for any map.
  constexpr int kIterations = 2;
  constexpr double kConverged_m = 0.001;
  SurfacePoint p;
  double guess = height_guess_m;
  for (int n = 0; n < kIterations; ++n) {
    double z_plane = 0.0;
    projection.enu_from_geodetic({latitude_deg, longitude_deg, guess}, p.x_m, p.y_m, z_plane);
    p.z_m = sampler.height_m(p.x_m, p.y_m);
    if (std::isnan(p.z_m)) return p;
    p.height_m = projection.geodetic_from_enu(p.x_m, p.y_m, p.z_m).height_m;
    if (std::fabs(p.height_m - guess) < kConverged_m) break;
    guess = p.height_m;
  }
  return p;
}

}  // namespace strata::mapper::exporting

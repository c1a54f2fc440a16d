#pragma once
// Web Mercator tile arithmetic (the XYZ scheme, y from the north): at zoom z the world is 2^z x 2^z
// tiles of 256 px; a global pixel coordinate runs 0 .. 256 * 2^z from west and from north.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace strata::mapper::exporting {

inline constexpr int kWebTilePx = 256;
inline constexpr int kMaxWebZoom = 23;
// 2 pi * 6378137 m / 256 px: the ground size of a zoom-0 pixel at the equator.
inline constexpr double kEquatorMetresPerPixelZ0 = 2.0 * std::numbers::pi * 6378137.0 / kWebTilePx;
// Web Mercator's latitude limit (the map is square).
inline constexpr double kMaxMercatorLatitudeDeg = 85.05112877980659;

inline double world_px(int zoom) { return std::ldexp(static_cast<double>(kWebTilePx), zoom); }

inline double metres_per_pixel(int zoom, double latitude_deg) {
  return kEquatorMetresPerPixelZ0 * std::cos(latitude_deg * std::numbers::pi / 180.0) / std::ldexp(1.0, zoom);
}

// The first zoom whose pixel at this latitude is no larger than resolution_m, at most kMaxWebZoom.
inline int base_zoom_for(double resolution_m, double latitude_deg) {
  int z = 0;
  while (z < kMaxWebZoom && metres_per_pixel(z, latitude_deg) > resolution_m) ++z;
  return z;
}

inline double global_px_x(double longitude_deg, int zoom) { return (longitude_deg + 180.0) / 360.0 * world_px(zoom); }
inline double global_px_y(double latitude_deg, int zoom) {
  const double phi = std::clamp(latitude_deg, -kMaxMercatorLatitudeDeg, kMaxMercatorLatitudeDeg) * std::numbers::pi / 180.0;
  return (1.0 - std::asinh(std::tan(phi)) / std::numbers::pi) / 2.0 * world_px(zoom);
}
inline double longitude_of_px(double gx, int zoom) { return gx / world_px(zoom) * 360.0 - 180.0; }
inline double latitude_of_px(double gy, int zoom) {
  return std::atan(std::sinh(std::numbers::pi * (1.0 - 2.0 * gy / world_px(zoom)))) * 180.0 / std::numbers::pi;
}

}  // namespace strata::mapper::exporting

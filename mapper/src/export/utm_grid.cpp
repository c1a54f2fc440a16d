#include "utm_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::mapper::exporting {

UtmRaster utm_raster_covering(const MapProjection& projection, const EnuBox& box, double pixel_m) {
  // The ENU box's edges are curves in UTM (the scale changes along them): walk each edge.
  constexpr int kStepsPerEdge = 64;
  double e_min = std::numeric_limits<double>::infinity(), e_max = -e_min, n_min = e_min, n_max = -e_min;
  auto include = [&](double x, double y) {
    const Geodetic g = projection.geodetic_from_enu(x, y, 0.0);
    double e = 0.0, n = 0.0;
    projection.utm_from_geodetic(g.latitude_deg, g.longitude_deg, e, n);
    e_min = std::min(e_min, e);
    e_max = std::max(e_max, e);
    n_min = std::min(n_min, n);
    n_max = std::max(n_max, n);
  };
  for (int s = 0; s <= kStepsPerEdge; ++s) {
    const double f = static_cast<double>(s) / kStepsPerEdge;
    const double x = box.x_min_m + f * (box.x_max_m - box.x_min_m), y = box.y_min_m + f * (box.y_max_m - box.y_min_m);
    include(x, box.y_min_m);
    include(x, box.y_max_m);
    include(box.x_min_m, y);
    include(box.x_max_m, y);
  }
  UtmRaster r;
  r.pixel_m = pixel_m;
  r.x_ul_m = (std::floor(e_min / pixel_m) - 1.0) * pixel_m;
  r.y_ul_m = (std::ceil(n_max / pixel_m) + 1.0) * pixel_m;
  r.width_px = static_cast<int>(std::ceil((e_max - r.x_ul_m) / pixel_m)) + 1;
  r.height_px = static_cast<int>(std::ceil((r.y_ul_m - n_min) / pixel_m)) + 1;
  return r;
}

}  // namespace strata::mapper::exporting

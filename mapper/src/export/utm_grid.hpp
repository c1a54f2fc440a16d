#pragma once
// The UTM raster that covers a map: pixel edges on multiples of the pixel size (so exports of one map
// line up), north up, rows from north to south. Pixel (col, row) covers
// [x_ul + col * px, x_ul + (col + 1) * px] x [y_ul - (row + 1) * px, y_ul - row * px].
#include "map_projection.hpp"
#include "map_sampler.hpp"

namespace strata::mapper::exporting {

struct UtmRaster {
  double x_ul_m = 0.0, y_ul_m = 0.0;  // outer corner of the top-left pixel (PixelIsArea)
  double pixel_m = 1.0;
  int width_px = 0, height_px = 0;
  double easting_m(int col) const { return x_ul_m + (col + 0.5) * pixel_m; }
  double northing_m(int row) const { return y_ul_m - (row + 0.5) * pixel_m; }
};

// The smallest such raster holding the map-frame box at the anchor's height (a one-pixel margin covers
// the box's points at other heights, which move by height * d / R).
UtmRaster utm_raster_covering(const MapProjection& projection, const EnuBox& box, double pixel_m);

}  // namespace strata::mapper::exporting

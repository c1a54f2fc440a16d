// The resampling exports' interpolated verticals (mapper/src/export/block_verticals.hpp) against the
// exact per-pixel transform straight from GeographicLib (UTM -> WGS84 -> LocalCartesian at several
// ellipsoidal heights): the largest deviation over every pixel of 256 px blocks, for UTM blocks at
// 0.05 to 0.5 m up to 10 km from the anchor, 2.9 deg from the central meridian, in both hemispheres,
// and for Web Mercator tiles at the base zoom.
#include "block_verticals.hpp"

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/TransverseMercator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "web_mercator.hpp"

namespace strata::mapper::exporting {
namespace {

constexpr int kSpanPx = 256;
constexpr double kHeights_m[] = {-50.0, 0.0, 300.0, 2000.0};

struct Case {
  GeodeticAnchor anchor;
  double east_m, north_m;  // the block's first pixel, from the anchor, map frame
};

const Case kCases[] = {
    {{60.0, 11.9, 120.0}, 0.0, 0.0},           // zone 32, 2.9 deg east of its central meridian
    {{60.0, 11.9, 120.0}, 10'000.0, -10'000.0},
    {{-33.9, 18.4, 30.0}, -10'000.0, 5'000.0},  // zone 34 south
    {{41.0346708, -83.3057253, 281.69}, 1'100.0, -560.0},
    {{0.3, 5.0, 0.0}, 3'000.0, -40'000.0},      // across the equator, south of a northern anchor
};

MapGeoreference georeference(const GeodeticAnchor& a) {
  auto g = georeference_of(a);
  EXPECT_TRUE(g.ok());
  return g.value();
}

// The largest distance between the interpolated and the exact point at any of kHeights_m, over every
// pixel (col, row) of the block; geodetic gives each pixel centre's exact latitude and longitude.
template <typename Geodetic>
double max_deviation_m(const MapProjection& projection, const GeographicLib::LocalCartesian& local, double pixel_m, Geodetic&& geodetic) {
  const int step = BlockVerticals::node_step_px(pixel_m, kSpanPx);
  const BlockVerticals verticals(projection, kSpanPx, step, geodetic);
  double worst = 0.0;
  std::vector<Vertical> row(kSpanPx + 1);
  for (int r = 0; r <= kSpanPx; ++r) {
    verticals.row(r, row);  // what the exports use
    for (int c = 0; c <= kSpanPx; ++c) {
      double lat = 0.0, lon = 0.0;
      geodetic(c, r, lat, lon);
      const Vertical& v = row[static_cast<std::size_t>(c)];
      const Vertical single = verticals.at(c, r);
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_NEAR(single.base_m[k], v.base_m[k], 1e-9) << c << ", " << r;
        EXPECT_NEAR(single.up[k], v.up[k], 1e-12) << c << ", " << r;
      }
      for (const double h : kHeights_m) {
        double x = 0.0, y = 0.0, z = 0.0;
        local.Forward(lat, lon, h, x, y, z);
        const double dx = v.base_m[0] + h * v.up[0] - x, dy = v.base_m[1] + h * v.up[1] - y, dz = v.base_m[2] + h * v.up[2] - z;
        worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
  }
  return worst;
}

TEST(BlockVerticals, NodeSpacingStaysWithinItsBound) {
  EXPECT_EQ(BlockVerticals::node_step_px(0.05, 256), 256);
  EXPECT_EQ(BlockVerticals::node_step_px(0.1, 256), 256);
  EXPECT_EQ(BlockVerticals::node_step_px(0.15, 256), 128);
  EXPECT_EQ(BlockVerticals::node_step_px(0.5, 256), 32);
  EXPECT_EQ(BlockVerticals::node_step_px(100.0, 256), 1);
}

TEST(BlockVerticals, UtmBlocksMatchTheExactTransformWithinATenthOfAMillimetre) {
  double worst = 0.0;
  for (const Case& k : kCases) {
    const MapGeoreference geo = georeference(k.anchor);
    const MapProjection projection(geo);
    const GeographicLib::LocalCartesian local(k.anchor.latitude_deg, k.anchor.longitude_deg, k.anchor.height_m);
    // The block's first pixel centre: the UTM of the map-frame offset in the anchor's zone and
    // hemisphere (extended across the equator), on the pixel lattice.
    const GeographicLib::TransverseMercator& utm = GeographicLib::TransverseMercator::UTM();
    const double central_deg = 6.0 * geo.utm_zone - 183.0, false_east_m = 500'000.0, false_north_m = geo.utm_north ? 0.0 : 10'000'000.0;
    double lat = 0.0, lon = 0.0, h = 0.0, e0 = 0.0, n0 = 0.0;
    local.Reverse(k.east_m, k.north_m, 0.0, lat, lon, h);
    utm.Forward(central_deg, lat, lon, e0, n0);
    e0 += false_east_m;
    n0 += false_north_m;
    for (const double pixel_m : {0.05, 0.1, 0.15, 0.2, 0.5}) {
      const double e_first = (std::floor(e0 / pixel_m) + 0.5) * pixel_m, n_first = (std::floor(n0 / pixel_m) + 0.5) * pixel_m;
      const double d = max_deviation_m(projection, local, pixel_m, [&](int c, int r, double& la, double& lo) {
        utm.Reverse(central_deg, e_first + c * pixel_m - false_east_m, n_first - r * pixel_m - false_north_m, la, lo);
      });
      EXPECT_LT(d, 1e-4) << "anchor " << k.anchor.latitude_deg << ", " << k.anchor.longitude_deg << " at " << k.east_m << ", " << k.north_m
                         << " m, " << pixel_m << " m pixels";
      worst = std::max(worst, d);
    }
  }
  std::printf("largest deviation of an interpolated vertical from the exact transform (UTM blocks): %.2g m\n", worst);
}

TEST(BlockVerticals, WebMercatorTilesMatchTheExactTransformWithinATenthOfAMillimetre) {
  double worst = 0.0;
  for (const Case& k : kCases) {
    const MapProjection projection(georeference(k.anchor));
    const GeographicLib::LocalCartesian local(k.anchor.latitude_deg, k.anchor.longitude_deg, k.anchor.height_m);
    double lat = 0.0, lon = 0.0, h = 0.0;
    local.Reverse(k.east_m, k.north_m, 0.0, lat, lon, h);
    for (const double cell_m : {0.05, 0.1, 0.2, 0.5}) {
      const int zoom = base_zoom_for(cell_m, k.anchor.latitude_deg);
      const double gx0 = std::floor(global_px_x(lon, zoom)), gy0 = std::floor(global_px_y(lat, zoom));
      const double d = max_deviation_m(projection, local, metres_per_pixel(zoom, k.anchor.latitude_deg), [&](int c, int r, double& la, double& lo) {
        la = latitude_of_px(gy0 + r + 0.5, zoom);
        lo = longitude_of_px(gx0 + c + 0.5, zoom);
      });
      EXPECT_LT(d, 1e-4) << "anchor " << k.anchor.latitude_deg << ", " << k.anchor.longitude_deg << ", zoom " << zoom;
      worst = std::max(worst, d);
    }
  }
  std::printf("largest deviation of an interpolated vertical from the exact transform (web tiles): %.2g m\n", worst);
}

// surface_point.hpp's height update: a point moved by dz along the map's z axis from the vertical's
// point at height g is at ellipsoidal height g + dz * up_z; against LocalCartesian::Reverse, 10 km from
// the anchor (the map's z axis 1.6 mrad off the normal).
TEST(BlockVerticals, HeightAlongTheMapAxisMatchesLocalCartesianReverse) {
  const GeodeticAnchor anchor{60.0, 11.9, 120.0};
  const MapProjection projection(georeference(anchor));
  const GeographicLib::LocalCartesian local(anchor.latitude_deg, anchor.longitude_deg, anchor.height_m);
  double lat = 0.0, lon = 0.0, h = 0.0;
  local.Reverse(8'000.0, -6'000.0, 0.0, lat, lon, h);
  const Vertical v = vertical_at(projection, lat, lon);
  double worst = 0.0;
  for (const double g : {-50.0, 100.0, 2000.0}) {
    for (const double dz : {-300.0, -10.0, 0.5, 100.0}) {
      const double x = v.base_m[0] + g * v.up[0], y = v.base_m[1] + g * v.up[1], z = v.base_m[2] + g * v.up[2] + dz;
      double la = 0.0, lo = 0.0, exact = 0.0;
      local.Reverse(x, y, z, la, lo, exact);
      worst = std::max(worst, std::fabs(g + dz * v.up[2] - exact));
    }
  }
  EXPECT_LT(worst, 1e-6);
  std::printf("largest height error of the linear update (300 m along the map's z, 10 km out): %.2g m\n", worst);
}

}  // namespace
}  // namespace strata::mapper::exporting

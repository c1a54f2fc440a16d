#pragma once
// A map with known content for the GIS export tests, and the truth about it computed straight from
// GeographicLib (not through the exporter's code):
//  - 3 x 2 tiles at 0.2 m, about 1.1 km east and 560 m south of the anchor (far enough that the map
//    frame's z and the ellipsoidal height differ by ~0.1 m);
//  - the DSM is the plane z = 5 + 0.02 x - 0.01 y (exact under bilinear sampling) with a 15 m spike in
//    one cell and an unobserved hole;
//  - the orthophoto is one background colour with a single marker cell of another, and no colour in
//    the hole.
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <memory>

#include "mapper_test_support.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::mapper::testing {

struct SyntheticMap {
  static constexpr double kRes = 0.2;
  static constexpr int kIx0 = 20, kIy0 = -12, kTilesX = 3, kTilesY = 2;
  static constexpr int kCellsX = kTilesX * kTileEdgeCells, kCellsY = kTilesY * kTileEdgeCells;
  // Local cell indices (0 .. kCellsX - 1, 0 .. kCellsY - 1) of the features.
  static constexpr int kSpikeI = 500, kSpikeJ = 120;
  static constexpr double kSpike_m = 15.0;
  static constexpr int kMarkerI = 200, kMarkerJ = 300;
  static constexpr int kHoleI0 = 300, kHoleI1 = 340, kHoleJ0 = 200, kHoleJ1 = 230;  // [I0, I1) x [J0, J1)
  static constexpr std::uint8_t kBackground[3] = {60, 90, 120};
  static constexpr std::uint8_t kMarker[3] = {240, 20, 200};

  GeodeticAnchor anchor;
  GeographicLib::LocalCartesian local;

  explicit SyntheticMap(const GeodeticAnchor& a) : anchor(a), local(a.latitude_deg, a.longitude_deg, a.height_m) {}

  static double plane_z(double x, double y) { return 5.0 + 0.02 * x - 0.01 * y; }
  static CellIndex cell(int i, int j) { return {std::int64_t{kIx0} * kTileEdgeCells + i, std::int64_t{kIy0} * kTileEdgeCells + j}; }
  static double centre_x(int i) { return (static_cast<double>(cell(i, 0).i) + 0.5) * kRes; }
  static double centre_y(int j) { return (static_cast<double>(cell(0, j).j) + 0.5) * kRes; }
  static bool in_hole(int i, int j) { return i >= kHoleI0 && i < kHoleI1 && j >= kHoleJ0 && j < kHoleJ1; }

  // Writes every tile; anchored unless local_only.
  std::unique_ptr<TileStore> write(const std::filesystem::path& dir, bool local_only = false) const {
    auto opened = TileStore::open(dir, GridGeometry{kRes}, local_only ? std::nullopt : std::optional<GeodeticAnchor>(anchor));
    EXPECT_TRUE(opened.ok()) << opened.error().message;
    auto store = std::move(opened).value();
    auto tile = std::make_unique<Tile>();
    for (int ty = 0; ty < kTilesY; ++ty) {
      for (int tx = 0; tx < kTilesX; ++tx) {
        clear_tile(*tile);
        for (int r = 0; r < kTileEdgeCells; ++r) {
          for (int c = 0; c < kTileEdgeCells; ++c) {
            const int i = tx * kTileEdgeCells + c, j = ty * kTileEdgeCells + r;
            if (in_hole(i, j)) continue;
            const auto k = static_cast<std::size_t>(r * kTileEdgeCells + c);
            const bool spike = i == kSpikeI && j == kSpikeJ, marker = i == kMarkerI && j == kMarkerJ;
            tile->elevation.height_m[k] = static_cast<float>(plane_z(centre_x(i), centre_y(j)) + (spike ? kSpike_m : 0.0));
            tile->elevation.variance_m2[k] = 0.01f;
            tile->elevation.count[k] = 1;
            for (std::size_t b = 0; b < 3; ++b) tile->ortho.rgb[3 * k + b] = marker ? kMarker[b] : kBackground[b];
            tile->ortho.nadir_quality[k] = 230;
            tile->ortho.observations[k] = 1;
            tile->updated_cs[k] = 1;
          }
        }
        EXPECT_TRUE(store->write({kIx0 + tx, kIy0 + ty}, *tile).ok());
      }
    }
    return store;
  }

  // WGS84 of a map-frame point.
  void geodetic(double x, double y, double z, double& lat, double& lon, double& h) const { local.Reverse(x, y, z, lat, lon, h); }

  int utm_zone() const { return GeographicLib::UTMUPS::StandardZone(anchor.latitude_deg, anchor.longitude_deg); }
  bool north() const { return anchor.latitude_deg >= 0.0; }
  int epsg() const { return (north() ? 32600 : 32700) + utm_zone(); }

  // UTM (in the anchor's zone and hemisphere) of a map-frame point.
  void utm(double x, double y, double z, double& e, double& n) const {
    double lat = 0.0, lon = 0.0, h = 0.0, gamma = 0.0, k = 0.0;
    local.Reverse(x, y, z, lat, lon, h);
    int zone = 0;
    bool northp = false;
    GeographicLib::UTMUPS::Forward(lat, lon, zone, northp, e, n, gamma, k, utm_zone());
    EXPECT_EQ(northp, north()) << "the test map must not cross the equator";
  }

  // The ellipsoidal height where the vertical through UTM (e, n) meets the DSM plane: Newton on
  // h -> z(h) - plane(x(h), y(h)), whose slope is close to 1.
  double plane_height_at_utm(double e, double n) const {
    double lat = 0.0, lon = 0.0;
    GeographicLib::UTMUPS::Reverse(utm_zone(), north(), e, n, lat, lon);
    double h = anchor.height_m;
    for (int it = 0; it < 8; ++it) {
      double x = 0.0, y = 0.0, z = 0.0;
      local.Forward(lat, lon, h, x, y, z);
      const double residual = z - plane_z(x, y);
      // d/dh of (z - plane) is ~ 1 minus the plane's slope along the tilted vertical: use a secant.
      double x2 = 0.0, y2 = 0.0, z2 = 0.0;
      local.Forward(lat, lon, h + 1.0, x2, y2, z2);
      h -= residual / ((z2 - plane_z(x2, y2)) - residual);
    }
    return h;
  }
};

}  // namespace strata::mapper::testing

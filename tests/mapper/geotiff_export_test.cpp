// The GeoTIFF exports read back by tools that are not Strata's: gdalinfo and GDAL's COG validator for
// the structure, geotiff.js for the georeference and the values, against truth from GeographicLib.
#include "strata/mapper/export/geotiff_export.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "export_synthetic_map.hpp"
#include "export_test_tools.hpp"

namespace strata::mapper {
namespace {

using testing::first;
using testing::SyntheticMap;
using testing::ToolLines;

// Far from the central meridian (zone 32, 2.9 deg east of 9 E at 60 N): a convergence of 2.5 deg, so
// the map grid is visibly rotated against UTM's (2.2 m over the map's 154 m).
constexpr GeodeticAnchor kNorthAnchor{60.0, 11.9, 120.0};
// Southern hemisphere (zone 34 south, EPSG 32734), 2.6 deg west of its central meridian.
constexpr GeodeticAnchor kSouthAnchor{-33.9, 18.4, 30.0};

struct Window {
  int col = 0, row = 0, width = 1, height = 1;
  std::vector<std::vector<double>> pixels;  // row-major, band values
  const std::vector<double>& at(int c, int r) const { return pixels[static_cast<std::size_t>((r - row) * width + (c - col))]; }
};

// What geotiff.js reads: the georeference and a window of values.
struct JsView {
  double origin_x = 0.0, origin_y = 0.0, res_x = 0.0, res_y = 0.0;
  int width = 0, height = 0, epsg = 0, bands = 0, images = 0;
  Window window;
};

JsView read_with_geotiff_js(const std::filesystem::path& tif, int col, int row, int width, int height) {
  ToolLines lines;
  std::string output;
  const std::string cmd = std::string(STRATA_NODE) + " " + STRATA_JS_DIR + "/read_geotiff.mjs " + tif.string() + " " + std::to_string(col) +
                          " " + std::to_string(row) + " " + std::to_string(width) + " " + std::to_string(height);
  EXPECT_TRUE(testing::run_tool(cmd, lines, output)) << cmd << "\n" << output;
  JsView v;
  auto num = [&](const char* key, std::size_t k) {
    const auto values = first(lines, key);
    return values.size() > k ? std::strtod(values[k].c_str(), nullptr) : std::nan("");
  };
  v.width = static_cast<int>(num("width", 0));
  v.height = static_cast<int>(num("height", 0));
  v.origin_x = num("origin", 0);
  v.origin_y = num("origin", 1);
  v.res_x = num("resolution", 0);
  v.res_y = num("resolution", 1);
  v.epsg = static_cast<int>(num("epsg", 0));
  v.bands = static_cast<int>(num("bands", 0));
  v.images = static_cast<int>(num("images", 0));
  v.window = {col, row, width, height, {}};
  const auto [begin, end] = lines.equal_range("pixel");
  for (auto it = begin; it != end; ++it) {
    std::vector<double> values;
    for (const std::string& s : it->second) values.push_back(std::strtod(s.c_str(), nullptr));
    v.window.pixels.push_back(values);
  }
  EXPECT_EQ(v.window.pixels.size(), static_cast<std::size_t>(width * height)) << output;
  return v;
}

// gdalinfo -json and the COG validator, through export_check_geotiff.py.
ToolLines check_with_gdal(const std::filesystem::path& tif) {
  ToolLines lines;
  std::string output;
  const std::string cmd = std::string(STRATA_PYTHON) + " " + STRATA_MAPPER_TEST_DIR + "/export_check_geotiff.py " + tif.string();
  EXPECT_TRUE(testing::run_tool(cmd, lines, output)) << cmd << "\n" << output;
  EXPECT_EQ(first(lines, "cog_valid"), std::vector<std::string>{"yes"}) << output;
  EXPECT_EQ(first(lines, "driver"), std::vector<std::string>{"GTiff"}) << output;
  EXPECT_EQ(first(lines, "layout"), std::vector<std::string>{"COG"}) << output;
  EXPECT_EQ(first(lines, "compression"), std::vector<std::string>{"DEFLATE"}) << output;
  EXPECT_EQ(first(lines, "area_or_point"), std::vector<std::string>{"Area"}) << output;
  return lines;
}

class GisTools : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!geotiff_export_available()) GTEST_SKIP() << "this build has no GDAL";
    std::string why;
    if (!testing::gdal_tools_available(why) || !testing::js_geotiff_available(why)) GTEST_SKIP() << why;
  }
};

// The pixel (as continuous column/row of pixel centres) where a UTM point lands.
void pixel_of(const JsView& v, double e, double n, double& col, double& row) {
  col = (e - v.origin_x) / v.res_x - 0.5;
  row = (n - v.origin_y) / v.res_y - 0.5;  // res_y is negative: rows run south
}

// The centroid of (value - baseline) over a window, in pixel-centre coordinates.
template <typename Baseline>
void centroid(const Window& w, int band, Baseline&& baseline, double& col, double& row) {
  double sum = 0.0, sc = 0.0, sr = 0.0;
  for (int r = w.row; r < w.row + w.height; ++r) {
    for (int c = w.col; c < w.col + w.width; ++c) {
      const double v = w.at(c, r)[static_cast<std::size_t>(band)];
      if (std::isnan(v)) continue;
      const double excess = std::max(0.0, v - baseline(c, r));
      sum += excess;
      sc += excess * c;
      sr += excess * r;
    }
  }
  col = sc / sum;
  row = sr / sum;
}

void check_dsm(const GeodeticAnchor& anchor, const std::string& name) {
  const SyntheticMap truth(anchor);
  const auto dir = testing::fresh_dir(name);
  auto store = truth.write(dir / "map");
  std::size_t last_done = 0, last_total = 0;
  auto r = export_dsm_geotiff(*store, dir / "dsm.tif", [&](std::size_t d, std::size_t t) {
    EXPECT_GE(d, last_done);
    last_done = d;
    last_total = t;
  });
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(last_done, last_total);
  EXPECT_EQ(r.value().epsg, truth.epsg());
  EXPECT_EQ(r.value().tiles, 6u);
  EXPECT_EQ(r.value().tiles_damaged, 0u);

  const ToolLines gdal = check_with_gdal(dir / "dsm.tif");
  EXPECT_EQ(first(gdal, "epsg"), std::vector<std::string>{std::to_string(truth.epsg())});
  const auto band = first(gdal, "band1");
  ASSERT_EQ(band.size(), 6u);
  EXPECT_EQ(band[0], "Float32");
  EXPECT_GE(std::stoi(band[2]), 1) << "overviews";
  EXPECT_EQ(band[3], "NaN") << "nodata";
  EXPECT_EQ(band[4] + "x" + band[5], "256x256");

  // The spike cell's centre, through GeographicLib, to UTM and to its pixel.
  const double sx = SyntheticMap::centre_x(SyntheticMap::kSpikeI), sy = SyntheticMap::centre_y(SyntheticMap::kSpikeJ);
  double se = 0.0, sn = 0.0;
  truth.utm(sx, sy, SyntheticMap::plane_z(sx, sy), se, sn);
  JsView head = read_with_geotiff_js(dir / "dsm.tif", 0, 0, 1, 1);
  double col = 0.0, row = 0.0;
  pixel_of(head, se, sn, col, row);
  const int c0 = static_cast<int>(std::lround(col)) - 4, r0 = static_cast<int>(std::lround(row)) - 4;
  const JsView v = read_with_geotiff_js(dir / "dsm.tif", c0, r0, 9, 9);

  // geotiff.js agrees with gdalinfo on the georeference: PixelIsArea, outer corner, one cell a pixel.
  EXPECT_EQ(v.epsg, truth.epsg());
  EXPECT_EQ(v.res_x, SyntheticMap::kRes);
  EXPECT_EQ(v.res_y, -SyntheticMap::kRes);
  const auto gt = first(gdal, "geotransform");
  ASSERT_EQ(gt.size(), 6u);
  EXPECT_EQ(std::strtod(gt[0].c_str(), nullptr), v.origin_x);
  EXPECT_EQ(std::strtod(gt[3].c_str(), nullptr), v.origin_y);
  EXPECT_GE(v.images, 2) << "full image plus overviews";
  // Pixel edges on multiples of the resolution, so exports of one map line up.
  EXPECT_NEAR(v.origin_x / SyntheticMap::kRes, std::round(v.origin_x / SyntheticMap::kRes), 1e-6);
  EXPECT_NEAR(v.origin_y / SyntheticMap::kRes, std::round(v.origin_y / SyntheticMap::kRes), 1e-6);
  // Every corner of the map lies inside the raster, at most 3 pixels from its edge.
  for (int corner = 0; corner < 4; ++corner) {
    const double x = (corner & 1) != 0 ? (SyntheticMap::kIx0 + SyntheticMap::kTilesX) * SyntheticMap::kRes * kTileEdgeCells
                                       : SyntheticMap::kIx0 * SyntheticMap::kRes * kTileEdgeCells;
    const double y = (corner & 2) != 0 ? (SyntheticMap::kIy0 + SyntheticMap::kTilesY) * SyntheticMap::kRes * kTileEdgeCells
                                       : SyntheticMap::kIy0 * SyntheticMap::kRes * kTileEdgeCells;
    double e = 0.0, n = 0.0, cc = 0.0, cr = 0.0;
    truth.utm(x, y, 0.0, e, n);
    pixel_of(v, e, n, cc, cr);
    EXPECT_GT(cc, -0.5);
    EXPECT_GT(cr, -0.5);
    EXPECT_LT(cc, v.width - 0.5);
    EXPECT_LT(cr, v.height - 0.5);
    EXPECT_TRUE(cc < 3.0 || cc > v.width - 4.0 || cr < 3.0 || cr > v.height - 4.0) << "corner " << corner << " is not on the raster's edge";
  }

  // Around the spike, the plane's truth is the baseline: the excess's centroid is where the spike's
  // centre lands (bilinear sampling makes it a tent of one cell's radius), to 0.1 pixel.
  auto plane_at = [&](int c, int rr) {
    return truth.plane_height_at_utm(v.origin_x + (c + 0.5) * v.res_x, v.origin_y + (rr + 0.5) * v.res_y);
  };
  double cc = 0.0, cr = 0.0;
  centroid(v.window, 0, plane_at, cc, cr);
  EXPECT_NEAR(cc, col, 0.1);
  EXPECT_NEAR(cr, row, 0.1);
  // The spike's pixel holds most of the spike (a tent sampled within half a pixel of its top).
  const int sc = static_cast<int>(std::lround(col)), sr = static_cast<int>(std::lround(row));
  EXPECT_GT(v.window.at(sc, sr)[0] - plane_at(sc, sr), 0.25 * SyntheticMap::kSpike_m);

  // Away from the features, every value is the ellipsoidal height of the plane, to 2 mm; the map
  // frame's z differs from it by ~d^2/2R, which the values must not keep.
  int checked = 0;
  for (int k = 1; k < 8; ++k) {
    const int c = head.width * k / 8, rr = head.height * k / 8;
    const JsView p = read_with_geotiff_js(dir / "dsm.tif", c, rr, 1, 1);
    const double value = p.window.pixels[0][0];
    if (std::isnan(value)) continue;  // the rotated map does not fill the raster's corners
    const double e = v.origin_x + (c + 0.5) * v.res_x, n = v.origin_y + (rr + 0.5) * v.res_y;
    const double h = truth.plane_height_at_utm(e, n);
    EXPECT_NEAR(value, h, 0.002) << "pixel " << c << ", " << rr;
    // The same point's map-frame z, plus the anchor's height, is off by centimetres.
    double lat = 0.0, lon = 0.0, x = 0.0, y = 0.0, z = 0.0;
    GeographicLib::UTMUPS::Reverse(truth.utm_zone(), truth.north(), e, n, lat, lon);
    truth.local.Forward(lat, lon, h, x, y, z);
    EXPECT_GT(std::fabs(value - (SyntheticMap::plane_z(x, y) + anchor.height_m)), 0.05);
    ++checked;
  }
  EXPECT_GE(checked, 5);

  // The hole's centre is nodata.
  const double hx = SyntheticMap::centre_x((SyntheticMap::kHoleI0 + SyntheticMap::kHoleI1) / 2);
  const double hy = SyntheticMap::centre_y((SyntheticMap::kHoleJ0 + SyntheticMap::kHoleJ1) / 2);
  double he = 0.0, hn = 0.0, hc = 0.0, hr = 0.0;
  truth.utm(hx, hy, SyntheticMap::plane_z(hx, hy), he, hn);
  pixel_of(v, he, hn, hc, hr);
  const JsView hole = read_with_geotiff_js(dir / "dsm.tif", static_cast<int>(std::lround(hc)), static_cast<int>(std::lround(hr)), 1, 1);
  EXPECT_TRUE(std::isnan(hole.window.pixels[0][0]));
}

TEST_F(GisTools, DsmGeoTiffFarFromTheCentralMeridian) { check_dsm(kNorthAnchor, "north"); }
TEST_F(GisTools, DsmGeoTiffInTheSouthernHemisphere) { check_dsm(kSouthAnchor, "south"); }

TEST_F(GisTools, OrthoGeoTiffHasRgbAlphaAndTheMarkerWhereItBelongs) {
  const SyntheticMap truth(kNorthAnchor);
  const auto dir = testing::fresh_dir("ortho");
  auto store = truth.write(dir / "map");
  auto r = export_ortho_geotiff(*store, dir / "ortho.tif");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ToolLines gdal = check_with_gdal(dir / "ortho.tif");
  EXPECT_EQ(first(gdal, "epsg"), std::vector<std::string>{"32632"});
  const char* interp[4] = {"Red", "Green", "Blue", "Alpha"};
  for (int b = 0; b < 4; ++b) {
    const auto band = first(gdal, "band" + std::to_string(b + 1));
    ASSERT_EQ(band.size(), 6u);
    EXPECT_EQ(band[0], "Byte");
    EXPECT_EQ(band[1], interp[b]);
    EXPECT_GE(std::stoi(band[2]), 1) << "overviews";
  }

  const double mx = SyntheticMap::centre_x(SyntheticMap::kMarkerI), my = SyntheticMap::centre_y(SyntheticMap::kMarkerJ);
  double me = 0.0, mn = 0.0, col = 0.0, row = 0.0;
  truth.utm(mx, my, SyntheticMap::plane_z(mx, my), me, mn);
  const JsView head = read_with_geotiff_js(dir / "ortho.tif", 0, 0, 1, 1);
  EXPECT_EQ(head.bands, 4);
  pixel_of(head, me, mn, col, row);
  const JsView v = read_with_geotiff_js(dir / "ortho.tif", static_cast<int>(std::lround(col)) - 4, static_cast<int>(std::lround(row)) - 4, 9, 9);
  double cc = 0.0, cr = 0.0;
  centroid(v.window, 0, [](int, int) { return double{SyntheticMap::kBackground[0]}; }, cc, cr);
  EXPECT_NEAR(cc, col, 0.1);
  EXPECT_NEAR(cr, row, 0.1);
  // Background away from the marker, opaque; the corner of the rotated raster outside the map, transparent.
  const auto& bg = v.window.at(v.window.col, v.window.row);
  EXPECT_EQ(bg, (std::vector<double>{60, 90, 120, 255}));
  const JsView corner = read_with_geotiff_js(dir / "ortho.tif", 0, 0, 1, 1);
  EXPECT_EQ(corner.window.pixels[0][3], 0.0);
  EXPECT_GT(r.value().valid_px, 0u);
  EXPECT_LT(r.value().valid_px, r.value().width_px * r.value().height_px);
}

TEST_F(GisTools, DamagedTileIsReportedAndExportedAsNodata) {
  const SyntheticMap truth(kNorthAnchor);
  const auto dir = testing::fresh_dir("damaged");
  auto store = truth.write(dir / "map");
  const TileKey damaged{SyntheticMap::kIx0 + 2, SyntheticMap::kIy0};
  {
    std::fstream f(store->tile_path(damaged), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  auto r = export_dsm_geotiff(*store, dir / "dsm.tif");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().tiles_damaged, 1u);
  ASSERT_EQ(store->events().size(), 1u);
  EXPECT_EQ(store->events()[0].kind, TileStoreEventKind::bad_payload_crc);
  EXPECT_EQ(store->events()[0].key, damaged);
  // The damaged tile's centre is nodata, a healthy tile's is not.
  for (const auto& [i, expect_nan] : {std::pair{2 * kTileEdgeCells + 128, true}, std::pair{kTileEdgeCells + 128, false}}) {
    const double x = SyntheticMap::centre_x(i), y = SyntheticMap::centre_y(128);
    double e = 0.0, n = 0.0, col = 0.0, row = 0.0;
    truth.utm(x, y, SyntheticMap::plane_z(x, y), e, n);
    const JsView head = read_with_geotiff_js(dir / "dsm.tif", 0, 0, 1, 1);
    pixel_of(head, e, n, col, row);
    const JsView p = read_with_geotiff_js(dir / "dsm.tif", static_cast<int>(std::lround(col)), static_cast<int>(std::lround(row)), 1, 1);
    EXPECT_EQ(std::isnan(p.window.pixels[0][0]), expect_nan) << "cell column " << i;
  }
}

}  // namespace
}  // namespace strata::mapper

// The web tile exports read back without Strata's code: PNGs decoded by GDAL's PNG driver, the MBTiles
// file by SQLite, tile and pixel positions from the Web Mercator formulas in docs/mapping-notes.md.
#include "strata/mapper/export/web_tiles_export.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cpl_vsi.h>
#include <gdal_priv.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "export_synthetic_map.hpp"

namespace strata::mapper {
namespace {

using testing::SyntheticMap;

constexpr GeodeticAnchor kAnchor{60.0, 11.9, 120.0};
constexpr int kPx = 256;

std::vector<std::uint8_t> slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A decoded tile: 256 x 256 RGBA, or empty when the PNG is absent.
using Rgba = std::vector<std::uint8_t>;

Rgba decode_png(const std::vector<std::uint8_t>& png) {
  if (png.empty()) return {};
  GDALAllRegister();
  static int counter = 0;
  const std::string name = "/vsimem/web_tiles_test_" + std::to_string(counter++) + ".png";
  VSIFCloseL(VSIFileFromMemBuffer(name.c_str(), const_cast<GByte*>(png.data()), png.size(), FALSE));
  auto* ds = static_cast<GDALDataset*>(GDALOpen(name.c_str(), GA_ReadOnly));
  EXPECT_NE(ds, nullptr);
  Rgba out(4 * kPx * kPx);
  if (ds != nullptr) {
    EXPECT_EQ(ds->GetRasterXSize(), kPx);
    EXPECT_EQ(ds->GetRasterYSize(), kPx);
    EXPECT_EQ(ds->GetRasterCount(), 4);
    EXPECT_EQ(ds->RasterIO(GF_Read, 0, 0, kPx, kPx, out.data(), kPx, kPx, GDT_Byte, 4, nullptr, 4, 4 * kPx, 1, nullptr), CE_None);
    GDALClose(ds);
  }
  VSIUnlink(name.c_str());
  return out;
}

const std::uint8_t* px(const Rgba& t, int x, int y) { return &t[4 * static_cast<std::size_t>(y * kPx + x)]; }

// The XYZ tile and the pixel within it of a point, from the formulas (y from the north).
struct TilePixel {
  int x = 0, y = 0;
  double px = 0.0, py = 0.0;  // continuous, in the tile, pixel centres at .5
};
TilePixel tile_pixel(double lat_deg, double lon_deg, int z) {
  const double n = std::ldexp(1.0, z);
  const double fx = (lon_deg + 180.0) / 360.0 * n;
  const double phi = lat_deg * std::numbers::pi / 180.0;
  const double fy = (1.0 - std::asinh(std::tan(phi)) / std::numbers::pi) / 2.0 * n;
  TilePixel t;
  t.x = static_cast<int>(std::floor(fx));
  t.y = static_cast<int>(std::floor(fy));
  t.px = (fx - t.x) * kPx;
  t.py = (fy - t.y) * kPx;
  return t;
}

int expected_base_zoom(double res_m, double lat_deg) {
  for (int z = 0; z < 23; ++z) {
    if (156543.03392804097 * std::cos(lat_deg * std::numbers::pi / 180.0) / std::ldexp(1.0, z) <= res_m) return z;
  }
  return 23;
}

class WebTiles : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!web_tiles_export_available() || !mbtiles_export_available()) GTEST_SKIP() << "this build has no GDAL or no SQLite";
  }
};

struct Mbtiles {
  sqlite3* db = nullptr;
  explicit Mbtiles(const std::filesystem::path& p) { EXPECT_EQ(sqlite3_open_v2(p.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK); }
  ~Mbtiles() { sqlite3_close(db); }
  std::map<std::string, std::string> metadata() const {
    std::map<std::string, std::string> m;
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, "SELECT name, value FROM metadata", -1, &s, nullptr);
    while (sqlite3_step(s) == SQLITE_ROW) {
      m[reinterpret_cast<const char*>(sqlite3_column_text(s, 0))] = reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
    }
    sqlite3_finalize(s);
    return m;
  }
  std::vector<std::uint8_t> tile(int z, int column, int row) const {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, "SELECT tile_data FROM tiles WHERE zoom_level = ? AND tile_column = ? AND tile_row = ?", -1, &s, nullptr);
    sqlite3_bind_int(s, 1, z);
    sqlite3_bind_int(s, 2, column);
    sqlite3_bind_int(s, 3, row);
    std::vector<std::uint8_t> out;
    if (sqlite3_step(s) == SQLITE_ROW) {
      const auto* b = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 0));
      out.assign(b, b + sqlite3_column_bytes(s, 0));
    }
    sqlite3_finalize(s);
    return out;
  }
  std::map<int, int> tiles_per_zoom() const {
    std::map<int, int> m;
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, "SELECT zoom_level, COUNT(*) FROM tiles GROUP BY zoom_level", -1, &s, nullptr);
    while (sqlite3_step(s) == SQLITE_ROW) m[sqlite3_column_int(s, 0)] = sqlite3_column_int(s, 1);
    sqlite3_finalize(s);
    return m;
  }
};

TEST_F(WebTiles, AKnownPointLandsInItsTileAndPixelInXyzAndMbtiles) {
  const SyntheticMap truth(kAnchor);
  const auto dir = testing::fresh_dir("web");
  auto store = truth.write(dir / "map");
  std::size_t last_done = 0, last_total = 0;
  auto xyz = export_xyz_tiles(*store, dir / "tiles", {}, [&](std::size_t d, std::size_t t) {
    last_done = d;
    last_total = t;
  });
  ASSERT_TRUE(xyz.ok()) << xyz.error().message;
  EXPECT_EQ(last_done, last_total);
  auto mb = export_mbtiles(*store, dir / "ortho.mbtiles");
  ASSERT_TRUE(mb.ok()) << mb.error().message;
  const int z = expected_base_zoom(SyntheticMap::kRes, kAnchor.latitude_deg);
  EXPECT_EQ(z, 19);  // 0.149 m/px at 60 N
  EXPECT_EQ(xyz.value().max_zoom, z);
  EXPECT_EQ(xyz.value().min_zoom, z - 6);
  EXPECT_EQ(mb.value().tiles_written, xyz.value().tiles_written);

  // The marker cell's centre, in WGS84 through GeographicLib, then tile and pixel from the formulas.
  const double mx = SyntheticMap::centre_x(SyntheticMap::kMarkerI), my = SyntheticMap::centre_y(SyntheticMap::kMarkerJ);
  double lat = 0.0, lon = 0.0, h = 0.0;
  truth.geodetic(mx, my, SyntheticMap::plane_z(mx, my), lat, lon, h);
  const TilePixel t = tile_pixel(lat, lon, z);
  ASSERT_TRUE(t.px > 4 && t.px < kPx - 4 && t.py > 4 && t.py < kPx - 4) << "move the marker away from the tile's edge";
  const std::filesystem::path file = dir / "tiles" / std::to_string(z) / std::to_string(t.x) / (std::to_string(t.y) + ".png");
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  const Rgba tile = decode_png(slurp(file));
  // The marker's excess red over the background: its centroid is the point, within 0.3 px (a web pixel
  // is 0.75 cells here), and its brightest pixel is the one the point falls in.
  double sum = 0.0, sx = 0.0, sy = 0.0;
  int best_x = 0, best_y = 0, best = -1;
  for (int y = static_cast<int>(t.py) - 4; y <= static_cast<int>(t.py) + 4; ++y) {
    for (int x = static_cast<int>(t.px) - 4; x <= static_cast<int>(t.px) + 4; ++x) {
      const int excess = px(tile, x, y)[0] - SyntheticMap::kBackground[0];
      EXPECT_EQ(px(tile, x, y)[3], 255);
      if (excess > best) {
        best = excess;
        best_x = x;
        best_y = y;
      }
      sum += excess;
      sx += excess * (x + 0.5);
      sy += excess * (y + 0.5);
    }
  }
  EXPECT_NEAR(sx / sum, t.px, 0.3);
  EXPECT_NEAR(sy / sum, t.py, 0.3);
  EXPECT_EQ(best_x, static_cast<int>(t.px));
  EXPECT_EQ(best_y, static_cast<int>(t.py));
  EXPECT_EQ(px(tile, best_x - 4, best_y)[0], SyntheticMap::kBackground[0]);

  // The hole is transparent.
  const double hx = SyntheticMap::centre_x((SyntheticMap::kHoleI0 + SyntheticMap::kHoleI1) / 2);
  const double hy = SyntheticMap::centre_y((SyntheticMap::kHoleJ0 + SyntheticMap::kHoleJ1) / 2);
  truth.geodetic(hx, hy, SyntheticMap::plane_z(hx, hy), lat, lon, h);
  const TilePixel hole = tile_pixel(lat, lon, z);
  const Rgba hole_tile = decode_png(slurp(dir / "tiles" / std::to_string(z) / std::to_string(hole.x) / (std::to_string(hole.y) + ".png")));
  ASSERT_FALSE(hole_tile.empty());
  EXPECT_EQ(px(hole_tile, static_cast<int>(hole.px), static_cast<int>(hole.py))[3], 0);

  // MBTiles holds the same PNG at the TMS row, and nothing at the XYZ row.
  const Mbtiles db(dir / "ortho.mbtiles");
  const int tms_row = (1 << z) - 1 - t.y;
  EXPECT_EQ(db.tile(z, t.x, tms_row), slurp(file));
  EXPECT_TRUE(db.tile(z, t.x, t.y).empty());
  const auto meta = db.metadata();
  for (const char* key : {"name", "format", "bounds", "center", "minzoom", "maxzoom", "type"}) EXPECT_EQ(meta.count(key), 1u) << key;
  EXPECT_EQ(meta.at("format"), "png");
  EXPECT_EQ(meta.at("type"), "overlay");
  EXPECT_EQ(meta.at("minzoom"), std::to_string(z - 6));
  EXPECT_EQ(meta.at("maxzoom"), std::to_string(z));
  double w = 0.0, s = 0.0, e = 0.0, n = 0.0;
  ASSERT_EQ(std::sscanf(meta.at("bounds").c_str(), "%lf,%lf,%lf,%lf", &w, &s, &e, &n), 4) << meta.at("bounds");
  truth.geodetic(mx, my, 0.0, lat, lon, h);
  EXPECT_TRUE(w < lon && lon < e && s < lat && lat < n) << meta.at("bounds");
  const auto per_zoom = db.tiles_per_zoom();
  for (int level = z - 6; level <= z; ++level) EXPECT_GE(per_zoom.count(level), 1u) << "zoom " << level;
  EXPECT_EQ(per_zoom.size(), 7u);
}

TEST_F(WebTiles, LowerZoomsAreTheAverageOfTheirObservedChildren) {
  const SyntheticMap truth(kAnchor);
  const auto dir = testing::fresh_dir("pyramid");
  auto store = truth.write(dir / "map");
  WebTilesConfig config;
  config.min_zoom = 17;
  auto r = export_xyz_tiles(*store, dir / "tiles", config);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().min_zoom, 17);
  EXPECT_FALSE(std::filesystem::exists(dir / "tiles" / "16"));
  std::size_t checked = 0;
  const int z = r.value().max_zoom;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "tiles" / std::to_string(z - 1))) {
    const int x = std::stoi(entry.path().filename().string());
    for (const auto& f : std::filesystem::directory_iterator(entry.path())) {
      const int y = std::stoi(f.path().stem().string());
      const Rgba parent = decode_png(slurp(f.path()));
      for (int q = 0; q < 4; ++q) {
        const int cx = 2 * x + (q & 1), cy = 2 * y + (q >> 1);
        const auto child_file = dir / "tiles" / std::to_string(z) / std::to_string(cx) / (std::to_string(cy) + ".png");
        const Rgba child = decode_png(std::filesystem::exists(child_file) ? slurp(child_file) : std::vector<std::uint8_t>{});
        for (int py = 0; py < kPx / 2; ++py) {
          for (int pxl = 0; pxl < kPx / 2; ++pxl) {
            const std::uint8_t* p = px(parent, (q & 1) * kPx / 2 + pxl, (q >> 1) * kPx / 2 + py);
            unsigned sum[3] = {0, 0, 0}, alpha = 0, observed = 0;
            for (int k = 0; k < 4 && !child.empty(); ++k) {
              const std::uint8_t* c = px(child, 2 * pxl + (k & 1), 2 * py + (k >> 1));
              alpha += c[3];
              if (c[3] == 0) continue;
              ++observed;
              for (int b = 0; b < 3; ++b) sum[b] += c[b];
            }
            ASSERT_EQ(p[3], (alpha + 2) / 4) << "tile " << x << "/" << y << " pixel " << pxl << ", " << py;
            if (observed == 0) continue;
            for (int b = 0; b < 3; ++b) ASSERT_EQ(p[b], (sum[b] + observed / 2) / observed);
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 1000u);
}

TEST_F(WebTiles, DamagedTileIsReportedAndLeftTransparent) {
  const SyntheticMap truth(kAnchor);
  const auto dir = testing::fresh_dir("damaged");
  auto store = truth.write(dir / "map");
  {
    std::fstream f(store->tile_path({SyntheticMap::kIx0, SyntheticMap::kIy0 + 1}), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(0);
    f.put('X');  // the magic
  }
  WebTilesConfig config;
  config.min_zoom = 18;
  auto r = export_mbtiles(*store, dir / "ortho.mbtiles", config);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().tiles_damaged, 1u);
  ASSERT_GE(store->events().size(), 1u);
  EXPECT_EQ(store->events()[0].kind, TileStoreEventKind::bad_header);
  // The marker was in that tile: where it was, the tile is transparent now.
  const double mx = SyntheticMap::centre_x(SyntheticMap::kMarkerI), my = SyntheticMap::centre_y(SyntheticMap::kMarkerJ);
  double lat = 0.0, lon = 0.0, h = 0.0;
  truth.geodetic(mx, my, SyntheticMap::plane_z(mx, my), lat, lon, h);
  const int z = r.value().max_zoom;
  const TilePixel t = tile_pixel(lat, lon, z);
  const Mbtiles db(dir / "ortho.mbtiles");
  const Rgba tile = decode_png(db.tile(z, t.x, (1 << z) - 1 - t.y));
  // No tile at all is transparent too (tiles with nothing observed are not written).
  if (!tile.empty()) {
    EXPECT_EQ(px(tile, static_cast<int>(t.px), static_cast<int>(t.py))[3], 0);
  }
}

}  // namespace
}  // namespace strata::mapper

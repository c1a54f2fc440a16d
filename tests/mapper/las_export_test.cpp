// The LAS export read back by a reader that is not Strata's (export_check_las.py: the ASPRS layout in
// Python's struct and numpy, the CRS record through GDAL's OSR), against truth from GeographicLib.
#include "strata/mapper/export/las_export.hpp"

#include <gtest/gtest.h>

#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <cstring>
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

constexpr GeodeticAnchor kNorthAnchor{60.0, 11.9, 120.0};  // zone 32 N, 2.9 deg east of its central meridian
constexpr GeodeticAnchor kSouthAnchor{-33.9, 18.4, 30.0};  // zone 34 S
constexpr double kMillimetre = 0.001;

bool reader_available(std::string& why) {
  if (std::system(STRATA_PYTHON " -c 'import numpy, osgeo.osr' > /dev/null 2>&1") != 0) {
    why = std::string(STRATA_PYTHON) + " lacks numpy or GDAL's bindings (python3-numpy, python3-gdal): run tools/install-deps.sh";
    return false;
  }
  return true;
}

struct LasPoint {
  double x = 0.0, y = 0.0, z = 0.0;
  std::uint16_t rgb[3] = {0, 0, 0};
};

struct ReadBack {
  ToolLines lines;
  std::string output;
  std::vector<LasPoint> points;
};

ReadBack read_back(const std::filesystem::path& las) {
  ReadBack r;
  const std::filesystem::path points = las.string() + ".points";
  const std::string cmd = std::string(STRATA_PYTHON) + " " + STRATA_MAPPER_TEST_DIR + "/export_check_las.py " + las.string() + " " + points.string();
  EXPECT_TRUE(testing::run_tool(cmd, r.lines, r.output)) << cmd << "\n" << r.output;
  std::ifstream in(points, std::ios::binary);
  for (;;) {
    LasPoint p;
    char record[30];
    if (!in.read(record, sizeof record)) break;
    std::memcpy(&p.x, record, 8);
    std::memcpy(&p.y, record + 8, 8);
    std::memcpy(&p.z, record + 16, 8);
    std::memcpy(p.rgb, record + 24, 6);
    r.points.push_back(p);
  }
  return r;
}

double num(const ToolLines& lines, const char* key, std::size_t k) {
  const auto v = first(lines, key);
  return v.size() > k ? std::strtod(v[k].c_str(), nullptr) : std::nan("");
}

constexpr std::size_t kObserved = std::size_t{SyntheticMap::kCellsX} * SyntheticMap::kCellsY -
                                  std::size_t{SyntheticMap::kHoleI1 - SyntheticMap::kHoleI0} * (SyntheticMap::kHoleJ1 - SyntheticMap::kHoleJ0);

// The DSM value the map stores for cell (i, j) (float, as in the tile).
double stored_height(int i, int j) {
  const bool spike = i == SyntheticMap::kSpikeI && j == SyntheticMap::kSpikeJ;
  return static_cast<double>(
      static_cast<float>(SyntheticMap::plane_z(SyntheticMap::centre_x(i), SyntheticMap::centre_y(j)) + (spike ? SyntheticMap::kSpike_m : 0.0)));
}

void expect_structure(const ReadBack& r, const LasReport& report) {
  EXPECT_EQ(first(r.lines, "signature"), std::vector<std::string>{"LASF"}) << r.output;
  EXPECT_EQ(first(r.lines, "version"), std::vector<std::string>{"1.4"});
  EXPECT_EQ(num(r.lines, "header_size", 0), 375.0);
  EXPECT_EQ(first(r.lines, "point_format"), (std::vector<std::string>{"7", "36"}));
  EXPECT_EQ(first(r.lines, "legacy"), (std::vector<std::string>{"0", "0", "0", "0", "0", "0"}));  // must be 0 for formats 6-10
  EXPECT_EQ(num(r.lines, "count", 0), static_cast<double>(kObserved));
  EXPECT_EQ(num(r.lines, "count", 1), static_cast<double>(kObserved));  // all first returns
  EXPECT_EQ(num(r.lines, "count", 2), 0.0);
  EXPECT_EQ(num(r.lines, "global_encoding", 0), 16.0);  // WKT
  EXPECT_EQ(first(r.lines, "size_ok"), std::vector<std::string>{"yes"});
  EXPECT_EQ(first(r.lines, "returns_ok"), std::vector<std::string>{"yes"});
  const auto vlr_end = first(r.lines, "vlr_end");
  ASSERT_EQ(vlr_end.size(), 2u);
  EXPECT_EQ(vlr_end[0], vlr_end[1]) << "the point data starts right after the records";
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(num(r.lines, "scale", k), 0.001);
    EXPECT_EQ(num(r.lines, "header_min", k), num(r.lines, "points_min", k)) << "axis " << k;
    EXPECT_EQ(num(r.lines, "header_max", k), num(r.lines, "points_max", k)) << "axis " << k;
    EXPECT_EQ(num(r.lines, "header_min", k), report.min_m[k]);
    // Offsets keep every coordinate within int32 at 1 mm.
    EXPECT_LT(std::fabs(num(r.lines, "header_min", k) - num(r.lines, "offset", k)), 2.0e6);
    EXPECT_LT(std::fabs(num(r.lines, "header_max", k) - num(r.lines, "offset", k)), 2.0e6);
  }
  const double year = num(r.lines, "creation", 0), day = num(r.lines, "creation", 1);
  EXPECT_GE(year, 2024.0);
  EXPECT_TRUE(day >= 1.0 && day <= 366.0);
  EXPECT_EQ(r.points.size(), kObserved);
  EXPECT_EQ(report.points, kObserved);
}

void expect_colour(const LasPoint& p, int i, int j) {
  const std::uint8_t* c = i == SyntheticMap::kMarkerI && j == SyntheticMap::kMarkerJ ? SyntheticMap::kMarker : SyntheticMap::kBackground;
  for (std::size_t b = 0; b < 3; ++b) EXPECT_EQ(p.rgb[b], c[b] * 257) << "cell " << i << ", " << j;
}

class LasExportTest : public ::testing::TestWithParam<GeodeticAnchor> {};

TEST_P(LasExportTest, EveryObservedCellIsOnePointInUtmWithEllipsoidalHeight) {
  std::string why;
  if (!reader_available(why)) GTEST_SKIP() << why;
  const auto dir = testing::fresh_dir("las");
  std::filesystem::create_directories(dir);
  const SyntheticMap map(GetParam());
  auto store = map.write(dir / "map");
  auto exported = export_dsm_las(*store, dir / "points.las");
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  const LasReport& report = exported.value();
  EXPECT_EQ(report.epsg, map.epsg());
  const ReadBack r = read_back(dir / "points.las");
  expect_structure(r, report);
  EXPECT_EQ(first(r.lines, "vlr"), (std::vector<std::string>{"LASF_Projection", "2112", first(r.lines, "vlr").at(2)}));
  EXPECT_EQ(first(r.lines, "wkt_parsed"), std::vector<std::string>{"yes"});
  EXPECT_EQ(num(r.lines, "wkt_epsg", 0), map.epsg());
  EXPECT_EQ(first(r.lines, "wkt_same_as_epsg"), std::vector<std::string>{"yes"});
  EXPECT_EQ(std::abs(num(r.lines, "wkt_utm_zone", 0)), map.utm_zone());
  EXPECT_EQ(num(r.lines, "wkt_utm_zone", 0) > 0, map.north());

  // Each point back to its cell (UTM -> WGS84 -> map frame), then against the cell's own truth.
  std::vector<std::uint8_t> seen(std::size_t{SyntheticMap::kCellsX} * SyntheticMap::kCellsY, 0);
  double worst_m = 0.0;
  for (const LasPoint& p : r.points) {
    double lat = 0.0, lon = 0.0, x = 0.0, y = 0.0, z = 0.0;
    GeographicLib::UTMUPS::Reverse(map.utm_zone(), map.north(), p.x, p.y, lat, lon);
    map.local.Forward(lat, lon, p.z, x, y, z);
    const int i = static_cast<int>(std::floor(x / SyntheticMap::kRes)) - SyntheticMap::kIx0 * kTileEdgeCells;
    const int j = static_cast<int>(std::floor(y / SyntheticMap::kRes)) - SyntheticMap::kIy0 * kTileEdgeCells;
    ASSERT_TRUE(i >= 0 && i < SyntheticMap::kCellsX && j >= 0 && j < SyntheticMap::kCellsY) << "a point off the map";
    ASSERT_FALSE(SyntheticMap::in_hole(i, j)) << "a point in the hole";
    EXPECT_EQ(++seen[static_cast<std::size_t>(j * SyntheticMap::kCellsX + i)], 1) << "cell " << i << ", " << j << " twice";
    double e = 0.0, n = 0.0, tlat = 0.0, tlon = 0.0, h = 0.0;
    const double tz = stored_height(i, j);
    map.utm(SyntheticMap::centre_x(i), SyntheticMap::centre_y(j), tz, e, n);
    map.geodetic(SyntheticMap::centre_x(i), SyntheticMap::centre_y(j), tz, tlat, tlon, h);
    worst_m = std::max({worst_m, std::fabs(p.x - e), std::fabs(p.y - n), std::fabs(p.z - h)});
    expect_colour(p, i, j);
  }
  EXPECT_LE(worst_m, kMillimetre);
  // The map frame's z is not the ellipsoidal height 1.1 km from the anchor: the export converted it.
  double e = 0.0, n = 0.0, lat = 0.0, lon = 0.0, h = 0.0;
  map.utm(SyntheticMap::centre_x(0), SyntheticMap::centre_y(0), stored_height(0, 0), e, n);
  map.geodetic(SyntheticMap::centre_x(0), SyntheticMap::centre_y(0), stored_height(0, 0), lat, lon, h);
  EXPECT_GT(std::fabs(h - map.anchor.height_m - stored_height(0, 0)), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Anchors, LasExportTest, ::testing::Values(kNorthAnchor, kSouthAnchor),
                         [](const ::testing::TestParamInfo<GeodeticAnchor>& p) { return p.param.latitude_deg > 0.0 ? "North" : "South"; });

TEST(LasExport, AMapWithoutAnchorIsInTheMapFrameWithoutCrs) {
  std::string why;
  if (!reader_available(why)) GTEST_SKIP() << why;
  const auto dir = testing::fresh_dir("las_local");
  std::filesystem::create_directories(dir);
  const SyntheticMap map(kNorthAnchor);
  auto store = map.write(dir / "map", /*local_only=*/true);
  auto exported = export_dsm_las(*store, dir / "points.las");
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  EXPECT_EQ(exported.value().epsg, 0);
  const ReadBack r = read_back(dir / "points.las");
  expect_structure(r, exported.value());
  EXPECT_TRUE(first(r.lines, "vlr").empty()) << "no CRS record";
  EXPECT_EQ(first(r.lines, "wkt_epsg"), std::vector<std::string>{"none"});
  std::vector<std::uint8_t> seen(std::size_t{SyntheticMap::kCellsX} * SyntheticMap::kCellsY, 0);
  for (const LasPoint& p : r.points) {
    const int i = static_cast<int>(std::floor(p.x / SyntheticMap::kRes)) - SyntheticMap::kIx0 * kTileEdgeCells;
    const int j = static_cast<int>(std::floor(p.y / SyntheticMap::kRes)) - SyntheticMap::kIy0 * kTileEdgeCells;
    ASSERT_TRUE(i >= 0 && i < SyntheticMap::kCellsX && j >= 0 && j < SyntheticMap::kCellsY && !SyntheticMap::in_hole(i, j));
    EXPECT_EQ(++seen[static_cast<std::size_t>(j * SyntheticMap::kCellsX + i)], 1);
    EXPECT_NEAR(p.x, SyntheticMap::centre_x(i), 0.5 * kMillimetre + 1e-9);
    EXPECT_NEAR(p.y, SyntheticMap::centre_y(j), 0.5 * kMillimetre + 1e-9);
    EXPECT_NEAR(p.z, stored_height(i, j), 0.5 * kMillimetre + 1e-9);
    expect_colour(p, i, j);
  }
}

TEST(LasExport, ADamagedTileIsReportedAndLeftOut) {
  std::string why;
  if (!reader_available(why)) GTEST_SKIP() << why;
  const auto dir = testing::fresh_dir("las_damaged");
  std::filesystem::create_directories(dir);
  const SyntheticMap map(kNorthAnchor);
  auto store = map.write(dir / "map");
  const TileKey damaged{SyntheticMap::kIx0, SyntheticMap::kIy0 + 1};  // no hole cell in it
  {
    std::fstream f(store->tile_path(damaged), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  auto exported = export_dsm_las(*store, dir / "points.las");
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  EXPECT_EQ(exported.value().tiles_damaged, 1u);
  ASSERT_EQ(store->events().size(), 1u);
  EXPECT_EQ(store->events()[0].key, damaged);
  const ReadBack r = read_back(dir / "points.las");
  EXPECT_EQ(r.points.size(), kObserved - std::size_t{kTileCellCount});
  EXPECT_EQ(num(r.lines, "count", 0), static_cast<double>(r.points.size()));
  EXPECT_EQ(first(r.lines, "size_ok"), std::vector<std::string>{"yes"});
}

}  // namespace
}  // namespace strata::mapper

// The textured OBJ mesh export checked by a reader that is not Strata's (export_check_obj.py parses the
// OBJ, MTL and PNG itself): consistent faces and texture coordinates, a valid triangulation with its
// hole, the vertical error at every observed cell within the tolerance, the orthophoto marker where the
// texture coordinates say, in UTM against truth from GeographicLib.
#include "strata/mapper/export/mesh_export.hpp"

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "export_test_tools.hpp"
#include "mapper_test_support.hpp"

namespace strata::mapper {
namespace {

using testing::first;
using testing::ToolLines;

constexpr GeodeticAnchor kAnchor{60.0, 11.9, 120.0};  // zone 32 N, 2.9 deg from its central meridian

// 2 x 2 tiles at 0.2 m, 400 m east of the anchor: a slope with a Gaussian hill (or a plane), a
// rectangular hole, an orthophoto marker cell.
struct HillMap {
  static constexpr double kRes = 0.2, kSigma_m = 0.02;
  static constexpr int kIx0 = 8, kIy0 = -1, kCells = 2 * kTileEdgeCells;
  static constexpr int kHoleI0 = 300, kHoleI1 = 330, kHoleJ0 = 100, kHoleJ1 = 125;
  static constexpr int kMarkerI = 140, kMarkerJ = 360;
  static constexpr std::uint8_t kBackground[3] = {60, 90, 120}, kMarker[3] = {240, 20, 200};
  bool hill = true;

  static double x(int i) { return (kIx0 * kTileEdgeCells + i + 0.5) * kRes; }
  static double y(int j) { return (kIy0 * kTileEdgeCells + j + 0.5) * kRes; }
  static bool in_hole(int i, int j) { return i >= kHoleI0 && i < kHoleI1 && j >= kHoleJ0 && j < kHoleJ1; }
  double height(int i, int j) const {
    const double dx = i - 200.0, dy = j - 300.0;
    return static_cast<double>(static_cast<float>(5.0 + 0.02 * x(i) - 0.01 * y(j) + (hill ? 6.0 * std::exp(-(dx * dx + dy * dy) / (2.0 * 60.0 * 60.0)) : 0.0)));
  }

  std::unique_ptr<TileStore> write(const std::filesystem::path& dir, bool anchored) const {
    auto opened = TileStore::open(dir, GridGeometry{kRes}, anchored ? std::optional<GeodeticAnchor>(kAnchor) : std::nullopt);
    EXPECT_TRUE(opened.ok()) << opened.error().message;
    auto store = std::move(opened).value();
    auto tile = std::make_unique<Tile>();
    for (int ty = 0; ty < 2; ++ty) {
      for (int tx = 0; tx < 2; ++tx) {
        clear_tile(*tile);
        for (int r = 0; r < kTileEdgeCells; ++r) {
          for (int c = 0; c < kTileEdgeCells; ++c) {
            const int i = tx * kTileEdgeCells + c, j = ty * kTileEdgeCells + r;
            if (in_hole(i, j)) continue;
            const auto k = static_cast<std::size_t>(r * kTileEdgeCells + c);
            tile->elevation.height_m[k] = static_cast<float>(height(i, j));
            tile->elevation.variance_m2[k] = static_cast<float>(kSigma_m * kSigma_m);
            tile->elevation.count[k] = 3;
            const bool marker = i == kMarkerI && j == kMarkerJ;
            for (std::size_t b = 0; b < 3; ++b) tile->ortho.rgb[3 * k + b] = marker ? kMarker[b] : kBackground[b];
            tile->ortho.nadir_quality[k] = 230;
            tile->ortho.observations[k] = 1;
          }
        }
        EXPECT_TRUE(store->write({kIx0 + tx, kIy0 + ty}, *tile).ok());
      }
    }
    return store;
  }
};

bool tools_available(std::string& why) {
  if (std::system(STRATA_PYTHON " -c 'import numpy, osgeo.gdal' > /dev/null 2>&1") != 0) {
    why = std::string(STRATA_PYTHON) + " lacks numpy or GDAL's bindings (python3-numpy, python3-gdal): run tools/install-deps.sh";
    return false;
  }
  return true;
}

struct Sidecar {
  std::string crs;
  double origin[3] = {0.0, 0.0, 0.0};
};

Sidecar read_sidecar(const std::filesystem::path& path) {
  Sidecar s;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "crs") {
      words >> s.crs;
    } else if (key == "origin_m") {
      words >> s.origin[0] >> s.origin[1] >> s.origin[2];
    }
  }
  return s;
}

double num(const ToolLines& lines, const char* key, std::size_t k) {
  const auto v = first(lines, key);
  return v.size() > k ? std::strtod(v[k].c_str(), nullptr) : std::nan("");
}

// Runs the checker with the truth of every observed cell in the OBJ's frame; `to_obj` maps a map-frame
// point to it.
template <typename ToObj>
ToolLines check(const std::filesystem::path& obj, const HillMap& map, ToObj&& to_obj, double slack_m, const std::vector<std::string>& queries) {
  std::vector<double> truth, holes;
  for (int j = 0; j < HillMap::kCells; ++j) {
    for (int i = 0; i < HillMap::kCells; ++i) {
      const auto p = to_obj(HillMap::x(i), HillMap::y(j), HillMap::in_hole(i, j) ? 0.0 : map.height(i, j));
      if (HillMap::in_hole(i, j)) {
        holes.insert(holes.end(), {p[0], p[1]});
      } else {
        truth.insert(truth.end(), {p[0], p[1], p[2]});
      }
    }
  }
  const std::filesystem::path truth_path = obj.string() + ".truth", holes_path = obj.string() + ".holes";
  std::ofstream(truth_path, std::ios::binary).write(reinterpret_cast<const char*>(truth.data()), static_cast<std::streamsize>(truth.size() * 8));
  std::ofstream(holes_path, std::ios::binary).write(reinterpret_cast<const char*>(holes.data()), static_cast<std::streamsize>(holes.size() * 8));
  std::string cmd = std::string(STRATA_PYTHON) + " " + STRATA_MAPPER_TEST_DIR + "/export_check_obj.py " + obj.string() + " " +
                    truth_path.string() + " " + holes_path.string() + " " + std::to_string(slack_m);
  for (const std::string& q : queries) cmd += " " + q;
  ToolLines lines;
  std::string output;
  EXPECT_TRUE(testing::run_tool(cmd, lines, output)) << cmd << "\n" << output;
  EXPECT_EQ(first(lines, "done"), std::vector<std::string>{}) << output;  // the line exists (no values)
  EXPECT_EQ(lines.count("done"), 1u) << output;
  return lines;
}

void expect_valid_mesh(const ToolLines& lines, const MeshReport& report, double slack_m) {
  EXPECT_EQ(num(lines, "counts", 0), static_cast<double>(report.vertices));
  EXPECT_EQ(num(lines, "counts", 1), static_cast<double>(report.vertices));
  EXPECT_EQ(num(lines, "counts", 2), static_cast<double>(report.triangles));
  EXPECT_EQ(first(lines, "refs_ok"), std::vector<std::string>{"yes"});
  EXPECT_EQ(first(lines, "uv_in_range"), std::vector<std::string>{"yes"});
  EXPECT_EQ(num(lines, "cw_faces", 0), 0.0);
  EXPECT_EQ(num(lines, "degenerate_faces", 0), 0.0);
  EXPECT_EQ(num(lines, "duplicate_faces", 0), 0.0);
  EXPECT_EQ(num(lines, "duplicate_vertices", 0), 0.0);
  EXPECT_EQ(num(lines, "unused_vertices", 0), 0.0);
  EXPECT_EQ(num(lines, "bad_edges", 0), 0.0) << "an edge in more than two faces, or twice in one direction";
  EXPECT_EQ(num(lines, "euler", 0), 0.0) << "a square with one hole: V - E + F = 0";
  EXPECT_EQ(num(lines, "cells", 2), 0.0) << "observed cells outside every face";
  EXPECT_EQ(num(lines, "cells", 4), 0.0) << "cells inside two faces";
  EXPECT_EQ(num(lines, "holes", 2), 0.0) << "hole cells under a face";
  EXPECT_GT(num(lines, "holes", 0), 0.0);
  EXPECT_LE(num(lines, "max_dz", 0), report.max_height_error_m + slack_m);
  EXPECT_EQ(report.uncovered_cells, 0u);
  EXPECT_TRUE(report.reached_tolerance);
}

std::string query(double x, double y) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6f,%.6f", x, y);
  return buf;
}

void expect_colour(const ToolLines& lines, const std::string& q, const std::uint8_t* rgb) {
  const auto [begin, end] = lines.equal_range("query");
  for (auto it = begin; it != end; ++it) {
    if (it->second.empty() || it->second[0] != q) continue;
    ASSERT_GE(it->second.size(), 4u) << q << ": no face there";
    for (std::size_t b = 0; b < 3; ++b) EXPECT_EQ(std::stoi(it->second[1 + b]), rgb[b]) << q << " band " << b;
    return;
  }
  ADD_FAILURE() << "no answer for " << q;
}

TEST(MeshExport, AnAnchoredHillIsAValidTexturedTriangulationInUtm) {
  std::string why;
  if (!tools_available(why)) GTEST_SKIP() << why;
  const auto dir = testing::fresh_dir("mesh");
  const HillMap map;
  auto store = map.write(dir / "map", true);
  std::filesystem::create_directories(dir / "out");
  auto exported = export_mesh(*store, dir / "out" / "mesh.obj");
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  const MeshReport& report = exported.value();
  // The tolerance defaults to twice the cells' standard deviation (2 cm), to the histogram's 1 mm.
  EXPECT_NEAR(report.max_height_error_m, 2.0 * HillMap::kSigma_m, 0.002);
  EXPECT_EQ(report.epsg, 32632);
  EXPECT_EQ(report.texture_width_px, HillMap::kCells);
  EXPECT_EQ(report.cells_per_texel, 1);
  for (const char* f : {"mesh.mtl", "mesh_texture.png", "mesh.origin.txt", "mesh.prj"}) EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  const Sidecar side = read_sidecar(dir / "out" / "mesh.origin.txt");
  EXPECT_EQ(side.crs, "EPSG:32632");
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(side.origin[k], report.origin_m[k]);

  const GeographicLib::LocalCartesian local(kAnchor.latitude_deg, kAnchor.longitude_deg, kAnchor.height_m);
  const int zone = GeographicLib::UTMUPS::StandardZone(kAnchor.latitude_deg, kAnchor.longitude_deg);
  auto to_obj = [&](double x, double y, double z) {
    double lat = 0.0, lon = 0.0, h = 0.0, e = 0.0, n = 0.0, gamma = 0.0, k = 0.0;
    local.Reverse(x, y, z, lat, lon, h);
    int z_out = 0;
    bool north = false;
    GeographicLib::UTMUPS::Forward(lat, lon, z_out, north, e, n, gamma, k, zone);
    return std::array<double, 3>{e - side.origin[0], n - side.origin[1], h - side.origin[2]};
  };
  const std::array<double, 3> marker = to_obj(HillMap::x(HillMap::kMarkerI), HillMap::y(HillMap::kMarkerJ), map.height(HillMap::kMarkerI, HillMap::kMarkerJ));
  const std::array<double, 3> beside = to_obj(HillMap::x(HillMap::kMarkerI + 2), HillMap::y(HillMap::kMarkerJ), map.height(HillMap::kMarkerI + 2, HillMap::kMarkerJ));
  const std::string q_marker = query(marker[0], marker[1]), q_beside = query(beside[0], beside[1]);
  const ToolLines lines = check(dir / "out" / "mesh.obj", map, to_obj, 0.001, {q_marker, q_beside});
  // 0.1 mm of OBJ rounding and the projection's curvature over a face, far below a millimetre.
  expect_valid_mesh(lines, report, 0.001);
  EXPECT_EQ(first(lines, "texture"), (std::vector<std::string>{"mesh_texture.png", "3", "512", "512"}));
  expect_colour(lines, q_marker, HillMap::kMarker);
  expect_colour(lines, q_beside, HillMap::kBackground);
  EXPECT_LT(report.triangles, 2u * 511u * 511u / 10u) << "simplified";
}

TEST(MeshExport, APlaneDropsNinetyPercentOfTheTrianglesInTheMapFrame) {
  std::string why;
  if (!tools_available(why)) GTEST_SKIP() << why;
  const auto dir = testing::fresh_dir("mesh_plane");
  HillMap map;
  map.hill = false;
  auto store = map.write(dir / "map", false);
  MeshConfig config;
  config.max_height_error_m = 0.01;
  std::filesystem::create_directories(dir / "out");
  auto exported = export_mesh(*store, dir / "out" / "plane.obj", config);
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  const MeshReport& report = exported.value();
  EXPECT_EQ(report.epsg, 0);
  EXPECT_EQ(report.max_height_error_m, 0.01);
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "plane.prj"));
  const Sidecar side = read_sidecar(dir / "out" / "plane.origin.txt");
  EXPECT_EQ(side.crs, "none:");
  auto to_obj = [&](double x, double y, double z) { return std::array<double, 3>{x - side.origin[0], y - side.origin[1], z - side.origin[2]}; };
  const ToolLines lines = check(dir / "out" / "plane.obj", map, to_obj, 0.0001, {query(HillMap::x(HillMap::kMarkerI) - side.origin[0], HillMap::y(HillMap::kMarkerJ) - side.origin[1])});
  expect_valid_mesh(lines, report, 0.0002);
  expect_colour(lines, query(HillMap::x(HillMap::kMarkerI) - side.origin[0], HillMap::y(HillMap::kMarkerJ) - side.origin[1]), HillMap::kMarker);
  const std::size_t full = 2u * 511u * 511u;
  EXPECT_LE(report.triangles * 10, full) << report.triangles << " of " << full;
}

TEST(MeshExport, ABigMapGetsACoarserTextureWithinItsLimit) {
  std::string why;
  if (!tools_available(why)) GTEST_SKIP() << why;
  const auto dir = testing::fresh_dir("mesh_texture");
  const HillMap map;
  auto store = map.write(dir / "map", false);
  MeshConfig config;
  config.max_texture_px = 200;  // 512 cells: 4 cells a texel
  std::filesystem::create_directories(dir / "out");
  auto exported = export_mesh(*store, dir / "out" / "mesh.obj", config);
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  EXPECT_EQ(exported.value().cells_per_texel, 4);
  EXPECT_EQ(exported.value().texture_width_px, 128);
  EXPECT_EQ(exported.value().texture_height_px, 128);
}

TEST(MeshExport, AMapWithoutTilesIsAnError) {
  const auto dir = testing::fresh_dir("mesh_empty");
  auto store = TileStore::open(dir / "map", GridGeometry{0.2});
  ASSERT_TRUE(store.ok());
  auto exported = export_mesh(*store.value(), dir / "mesh.obj");
  ASSERT_FALSE(exported.ok());
  EXPECT_NE(exported.error().message.find("no tiles"), std::string::npos) << exported.error().message;
}

}  // namespace
}  // namespace strata::mapper

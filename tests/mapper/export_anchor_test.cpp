// The geodetic anchor in map.txt: written with its UTM zone, read back exactly, checked on reopen,
// and a directory from before anchors (or without one) stays a valid local-only map.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "mapper_test_support.hpp"
#include "strata/mapper/export/geotiff_export.hpp"
#include "strata/mapper/export/web_tiles_export.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::mapper {
namespace {

using testing::fresh_dir;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::trunc) << text;
}

constexpr const char* kLocalManifest = "strata tile map\nformat 1\ntile_edge_cells 256\nresolution_m 0.10000000000000001\n";

TEST(MapAnchor, IsWrittenWithItsUtmZoneAndReadBackExactly) {
  const auto dir = fresh_dir("anchor");
  const GeodeticAnchor anchor{47.376888, 8.541694, 408.25};
  {
    auto store = TileStore::open(dir, GridGeometry{0.1}, anchor);
    ASSERT_TRUE(store.ok()) << store.error().message;
    ASSERT_TRUE(store.value()->georeference().has_value());
    EXPECT_EQ(store.value()->georeference()->epsg(), 32632);
  }
  EXPECT_EQ(slurp(dir / "map.txt"), std::string(kLocalManifest) +
                                        "anchor lat_deg 47.376888 lon_deg 8.541694 height_m 408.25\n"
                                        "utm_zone 32 north epsg 32632\n");
  auto reopened = TileStore::open_existing(dir);
  ASSERT_TRUE(reopened.ok()) << reopened.error().message;
  const auto& geo = reopened.value()->georeference();
  ASSERT_TRUE(geo.has_value());
  EXPECT_EQ(geo->anchor, anchor);  // bit-exact
  EXPECT_EQ(geo->utm_zone, 32);
  EXPECT_TRUE(geo->utm_north);
  EXPECT_TRUE(TileStore::open(dir, GridGeometry{0.1}, anchor).ok());
}

TEST(MapAnchor, ZoneAndHemisphereFollowTheAnchor) {
  auto south = georeference_of({-33.9, 18.4, 30.0});
  ASSERT_TRUE(south.ok());
  EXPECT_EQ(south.value().utm_zone, 34);
  EXPECT_FALSE(south.value().utm_north);
  EXPECT_EQ(south.value().epsg(), 32734);
  // South-west Norway is in zone 32, not in the 31 its longitude alone gives.
  auto norway = georeference_of({60.5, 4.5, 0.0});
  ASSERT_TRUE(norway.ok());
  EXPECT_EQ(norway.value().epsg(), 32632);
  EXPECT_EQ(georeference_of({0.0, -180.0, 0.0}).value().epsg(), 32601);
  for (const GeodeticAnchor bad : {GeodeticAnchor{85.0, 0.0, 0.0}, GeodeticAnchor{-80.5, 0.0, 0.0}, GeodeticAnchor{10.0, 181.0, 0.0},
                                   GeodeticAnchor{10.0, 0.0, std::nan("")}}) {
    auto g = georeference_of(bad);
    ASSERT_FALSE(g.ok());
    EXPECT_EQ(g.error().code, core::ErrorCode::invalid_argument);
  }
  auto refused = TileStore::open(fresh_dir("polar"), GridGeometry{0.1}, GeodeticAnchor{85.0, 0.0, 0.0});
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("latitude"), std::string::npos) << refused.error().message;
}

TEST(MapAnchor, AnotherAnchorOnReopenIsRefusedLikeAnotherGeometry) {
  const auto dir = fresh_dir("mismatch");
  ASSERT_TRUE(TileStore::open(dir, GridGeometry{0.1}, GeodeticAnchor{47.0, 8.0, 400.0}).ok());
  for (const auto& other : {std::optional<GeodeticAnchor>(GeodeticAnchor{47.0, 8.0, 400.5}), std::optional<GeodeticAnchor>()}) {
    auto r = TileStore::open(dir, GridGeometry{0.1}, other);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, core::ErrorCode::config_error);
    EXPECT_NE(r.error().message.find("another map geometry or anchor"), std::string::npos) << r.error().message;
  }
  // A local-only map does not acquire an anchor either.
  const auto local = fresh_dir("local");
  ASSERT_TRUE(TileStore::open(local, GridGeometry{0.1}).ok());
  EXPECT_FALSE(TileStore::open(local, GridGeometry{0.1}, GeodeticAnchor{47.0, 8.0, 400.0}).ok());
}

TEST(MapAnchor, MapDirectoriesWithoutAnAnchorStayReadable) {
  const auto dir = fresh_dir("old");
  write_text(dir / "map.txt", kLocalManifest);  // as written before anchors existed
  auto store = TileStore::open_existing(dir);
  ASSERT_TRUE(store.ok()) << store.error().message;
  EXPECT_FALSE(store.value()->georeference().has_value());
  EXPECT_EQ(store.value()->geometry().resolution_m, 0.1);
  // Their georeferenced exports are refused with the reason, and write nothing.
  const auto out = fresh_dir("out");
  auto tif = export_dsm_geotiff(*store.value(), out / "dsm.tif");
  ASSERT_FALSE(tif.ok());
  if (geotiff_export_available()) {
    EXPECT_EQ(tif.error().code, core::ErrorCode::config_error);
    EXPECT_NE(tif.error().message.find("no geodetic anchor"), std::string::npos) << tif.error().message;
  } else {
    EXPECT_NE(tif.error().message.find("this build has no GDAL"), std::string::npos) << tif.error().message;
  }
  EXPECT_FALSE(export_ortho_geotiff(*store.value(), out / "ortho.tif").ok());
  EXPECT_FALSE(export_xyz_tiles(*store.value(), out / "tiles").ok());
  auto mb = export_mbtiles(*store.value(), out / "ortho.mbtiles");
  ASSERT_FALSE(mb.ok());
  if (mbtiles_export_available()) {
    EXPECT_NE(mb.error().message.find("no geodetic anchor"), std::string::npos) << mb.error().message;
  }
  EXPECT_FALSE(std::filesystem::exists(out / "dsm.tif"));
  EXPECT_FALSE(std::filesystem::exists(out / "ortho.tif"));
  EXPECT_FALSE(std::filesystem::exists(out / "tiles"));
  EXPECT_FALSE(std::filesystem::exists(out / "tiles.part"));
  EXPECT_FALSE(std::filesystem::exists(out / "ortho.mbtiles"));
}

TEST(MapAnchor, MalformedAnchorLinesAreErrorsNamingTheFile) {
  for (const std::string line : {"anchor lat_deg 47.0 lon_deg 8.0\n", "anchor 47.0 8.0 400.0\n",
                                  "anchor lat_deg 47.0 lon_deg 8.0 height_m 400.0 extra\n", "anchor lat_deg nan lon_deg 8.0 height_m 4\n",
                                  "anchor lat_deg 95.0 lon_deg 8.0 height_m 4\n"}) {
    const auto dir = fresh_dir("malformed");
    write_text(dir / "map.txt", std::string(kLocalManifest) + line + "utm_zone 32 north epsg 32632\n");
    auto r = TileStore::open_existing(dir);
    ASSERT_FALSE(r.ok()) << line;
    EXPECT_EQ(r.error().code, core::ErrorCode::corrupt_data) << line;
    EXPECT_NE(r.error().message.find((dir / "map.txt").string()), std::string::npos) << r.error().message;
  }
  // A UTM line that does not follow from the anchor is a mismatch too.
  const auto dir = fresh_dir("zone");
  write_text(dir / "map.txt", std::string(kLocalManifest) + "anchor lat_deg 47 lon_deg 8 height_m 400\nutm_zone 31 north epsg 32631\n");
  EXPECT_FALSE(TileStore::open_existing(dir).ok());
}

}  // namespace
}  // namespace strata::mapper

// The daemon's tiled map (config `mapping:`): the real drivers' samples, at the pose of their capture
// time, into the tile map, flushed to its directory when the run ends and exported when configured.
// In the room, the lidar and the depth camera at the true pose must put the walls where the room has
// them, clear the floor around the vehicle and give the floor's height (not the ceiling's, seen from below); over the field, the gimbal
// camera's frames must drape onto the ground plane and export as a GeoTIFF. Nothing allocates after
// start-up, the same seed gives byte-identical tiles, and a broken `mapping:` section is refused with
// the key that is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "record_test_support.hpp"
#include "strata/mapper/export/geotiff_export.hpp"
#include "strata/mapper/tile_store.hpp"
#include "strata/sim/world/room_world.hpp"

namespace strata::apps {
namespace {

using testing::fresh_dir;
using testing::parse_or_fail;
using testing::run_daemon;

std::string room_yaml(const std::filesystem::path& out, double seconds) {
  return "backend: sim\noutput_dir: " + out.string() + "\nrun: {duration_s: " + std::to_string(seconds) +
         ", seed: 3}\nhealth: {period_ms: 1000, print: false}\nsim: {world: room}\n"
         "mapping: {dir: map, resolution_m: 0.05, budget_mib: 16, pose: truth, lidar: lidar0, depth: depth0}\n"
         "devices:\n"
         "  - {name: lidar0, kind: rplidar, model: a2m8, mode: standard}\n"
         "  - {name: depth0, kind: d435i, width: 424, height: 240, fps: 15}\n";
}

// Every cell of every stored tile, with its centre.
template <typename Fn>
void for_each_cell(mapper::TileStore& store, Fn&& fn) {
  auto tile = std::make_unique<mapper::Tile>();
  const mapper::GridGeometry& grid = store.geometry();
  for (const mapper::TileKey& key : store.list_tiles()) {
    ASSERT_EQ(store.read(key, *tile), mapper::TileLoad::loaded);
    const mapper::CellIndex first = mapper::first_cell(key);
    for (int row = 0; row < mapper::kTileEdgeCells; ++row) {
      for (int col = 0; col < mapper::kTileEdgeCells; ++col) {
        const mapper::CellIndex c{first.i + col, first.j + row};
        fn(grid.cell_centre_x_m(c), grid.cell_centre_y_m(c), *tile, static_cast<std::size_t>(mapper::offset_in_tile(c)));
      }
    }
  }
}

bool in_furniture(const sim::world::RoomWorld& room, double x, double y, double margin_m) {
  for (const sim::world::RoomBox& b : room.furniture()) {
    if (x > b.min_m.x() - margin_m && x < b.max_m.x() + margin_m && y > b.min_m.y() - margin_m && y < b.max_m.y() + margin_m) {
      return true;
    }
  }
  return false;
}

double wall_distance_m(const sim::world::RoomWorld& room, double x, double y) {
  return std::min({std::abs(x), std::abs(room.size_m().x() - x), std::abs(y), std::abs(room.size_m().y() - y)});
}

TEST(Mapping, RoomHoverPutsTheWallsWhereTheRoomHasThemAndTheFloorAtItsHeight) {
  const auto out = fresh_dir("mapping_room");
  const DaemonConfig config = parse_or_fail(room_yaml(out, 20.0));
  const RunSummary s = run_daemon(config);
  EXPECT_EQ(s.allocations_after_startup, 0u);
  EXPECT_EQ(s.deadline_misses, 0u);
  const MappingSummary& m = s.mapping;
  ASSERT_TRUE(m.enabled);
  EXPECT_TRUE(m.flushed);
  EXPECT_GT(m.scans, 150u);         // about 10 revolutions a second
  EXPECT_GE(m.depth_frames, 290u);  // 15 fps, all but the last few in flight when the run stopped
  EXPECT_EQ(m.input_drops, 0u);
  EXPECT_EQ(m.no_pose + m.pose_too_old + m.pose_gap + m.bad_frames, 0u);
  EXPECT_GT(m.rays, 30'000u);  // 2 k samples a second, the returns among them
  EXPECT_GT(m.depth_points, 1'000'000u);
  EXPECT_EQ(m.tile_write_failures, 0u);

  const sim::world::RoomWorld room(3);
  auto store = mapper::TileStore::open_existing(out / "map");
  ASSERT_TRUE(store.ok()) << store.error().message;
  std::size_t occupied = 0, occupied_on_obstacles = 0, wall_cells = 0, floor_cells = 0, floor_good = 0, free_near_vehicle = 0,
              near_vehicle = 0;
  for_each_cell(*store.value(), [&](double x, double y, const mapper::Tile& t, std::size_t k) {
    const double wall_m = wall_distance_m(room, x, y);
    if (t.occupancy.log_odds_milli[k] > 500) {
      ++occupied;
      const bool obstacle = wall_m < 0.1 || in_furniture(room, x, y, 0.1) || x < 0.0 || y < 0.0 ||
                            x > room.size_m().x() || y > room.size_m().y();
      if (obstacle) ++occupied_on_obstacles;
      if (wall_m < 0.1) ++wall_cells;
    }
    // The hover sways 0.3 m about (3, 2): the cells within 0.4 m of it are free space every ray crossed.
    if (std::hypot(x - 3.0, y - 2.0) < 0.4) {
      ++near_vehicle;
      if (t.occupancy.log_odds_milli[k] < 0) ++free_near_vehicle;
    }
    if (t.elevation.count[k] > 0 && wall_m > 0.3 && !in_furniture(room, x, y, 0.2)) {
      ++floor_cells;
      // The top surface seen from above: the floor (the ceiling is above the camera). Seen from 1.5 to
      // 5 m away at grazing angles, where the D435i's error is about 2 % of the range.
      if (std::abs(static_cast<double>(t.elevation.height_m[k])) < 0.1) ++floor_good;
    }
  });
  EXPECT_GT(wall_cells, 200u) << "walls seen: about 10 m of wall at 5 cm cells";
  EXPECT_GT(static_cast<double>(occupied_on_obstacles), 0.97 * static_cast<double>(occupied))
      << occupied - occupied_on_obstacles << " of " << occupied << " occupied cells are in open space";
  EXPECT_GT(near_vehicle, 100u);
  EXPECT_EQ(free_near_vehicle, near_vehicle);
  EXPECT_GT(floor_cells, 200u);
  EXPECT_GT(static_cast<double>(floor_good), 0.97 * static_cast<double>(floor_cells))
      << floor_cells - floor_good << " of " << floor_cells << " open cells are more than 10 cm off the floor";
}

TEST(Mapping, SameSeedGivesByteIdenticalTiles) {
  const auto run_once = [](const std::string& name) {
    const auto out = fresh_dir(name);
    run_daemon(parse_or_fail(room_yaml(out, 3.0)));
    auto store = mapper::TileStore::open_existing(out / "map");
    EXPECT_TRUE(store.ok());
    std::string all;
    if (!store.ok()) return all;
    for (const mapper::TileKey& key : store.value()->list_tiles()) all += testing::read_text(store.value()->tile_path(key));
    return all;
  };
  const std::string a = run_once("mapping_det_a");
  EXPECT_GT(a.size(), 5'000u);
  EXPECT_EQ(a, run_once("mapping_det_b"));
}

// The field survey's first line at the true pose, a small camera so that it renders quickly: the
// frames drape onto the ground plane, tiles leave the pool as the vehicle flies on, and the
// orthophoto exports as a GeoTIFF in the anchor's UTM zone.
TEST(Mapping, FieldSurveyFramesDrapeOntoTheGroundAndExport) {
  const auto out = fresh_dir("mapping_field");
  // The GeoTIFF needs GDAL (the cross build has none): then the occupancy alone.
  const std::string layers = mapper::geotiff_export_available() ? "[ortho-tif, occupancy]" : "[occupancy]";
  const std::string yaml =
      "backend: sim\noutput_dir: " + out.string() + "\nrun: {duration_s: 60, seed: 4}\nhealth: {period_ms: 1000, print: false}\n"
      "sim: {world: field, flight: survey-100}\n"
      "navigation: {imu: imu0, gnss: gnss0, origin: {latitude_deg: 47.3977, longitude_deg: 8.5456, height_m: 488}}\n"
      "mapping: {dir: map, resolution_m: 0.5, budget_mib: 16, pose: truth, camera: cam0, ground_height_m: 0,\n"
      "          export: {to: export, layers: " + layers + "}}\n"
      "devices:\n"
      "  - {name: imu0, kind: bmi055}\n"
      "  - {name: gnss0, kind: gnss, rate_hz: 5, period_ms: 5, quality: rtk}\n"
      "  - {name: cam0, kind: gimbal, width: 320, height: 200, fps: 2, yaw_deg: 90, intrinsics: {fx: 250, cx: 159.5, cy: 99.5}}\n";
  const RunSummary s = run_daemon(parse_or_fail(yaml));
  EXPECT_EQ(s.allocations_after_startup, 0u);
  const MappingSummary& m = s.mapping;
  EXPECT_GE(m.camera_frames, 110u);  // 2 fps for 60 s, but the first frame (before the gimbal's first attitude)
  EXPECT_EQ(m.input_drops + m.no_pose + m.bad_frames + m.ortho_frames_without_dsm, 0u);
  EXPECT_GT(m.ortho_cells, 1'000'000u);
  EXPECT_GT(m.tiles_evicted, 0u);  // 16 MiB hold 9 tiles of 128 m: the line is longer
  EXPECT_TRUE(m.flushed);
  EXPECT_TRUE(m.exported);
  EXPECT_TRUE(std::filesystem::exists(out / "export" / "occupancy.pgm"));
  if (mapper::geotiff_export_available()) {
    EXPECT_GT(std::filesystem::file_size(out / "export" / "ortho.tif"), 10'000u);
  }
  const std::string json = testing::read_text(out / "summary.json");
  EXPECT_NE(json.find("\"mapping\": {\"dir\": "), std::string::npos);
  EXPECT_NE(json.find("\"exported\": true"), std::string::npos);
}

// At the navigation's pose in a hover, which never aligns: every sample is counted as without a pose,
// none fills the hand-over pools, and the summary says why nothing was mapped.
TEST(Mapping, WithoutAPoseEverySampleIsCountedAndTheRunSaysWhy) {
  const auto out = fresh_dir("mapping_no_pose");
  const std::string yaml =
      "backend: sim\noutput_dir: " + out.string() + "\nrun: {duration_s: 5, seed: 3}\nhealth: {period_ms: 1000, print: false}\n"
      "sim: {world: room}\nnavigation: {imu: imu0, gnss: gnss0}\n"
      "mapping: {dir: map, resolution_m: 0.05, budget_mib: 16, lidar: lidar0}\n"
      "devices:\n  - {name: imu0, kind: bmi055}\n  - {name: gnss0, kind: gnss}\n  - {name: lidar0, kind: rplidar}\n";
  const RunSummary s = run_daemon(parse_or_fail(yaml));
  EXPECT_FALSE(s.navigation.aligned);
  EXPECT_EQ(s.mapping.poses, 0u);
  EXPECT_EQ(s.mapping.scans, 0u);
  EXPECT_GT(s.mapping.no_pose, 40u);  // about ten revolutions a second
  EXPECT_EQ(s.mapping.input_drops, 0u);
  EXPECT_TRUE(s.mapping.flushed);
  bool said = false;
  for (const std::string& w : s.warnings) said = said || w.find("mapping: no pose ever came") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Mapping, ABrokenMappingSectionIsRefusedWithItsKey) {
  const auto out = fresh_dir("mapping_bad");
  const std::string head = "backend: sim\noutput_dir: " + out.string() + "\nsim: {world: room}\n";
  const std::string devices = "devices:\n  - {name: lidar0, kind: rplidar}\n  - {name: depth0, kind: d435i}\n";
  const auto error_of = [&](const std::string& mapping) {
    auto parsed = parse_config(head + mapping + devices, "bad.yaml");
    return parsed.ok() ? std::string("accepted") : parsed.error().message;
  };
  EXPECT_NE(error_of("mapping: {dir: map, lidar: lidar0}\n").find("mapping.pose: 'navigation' needs a navigation: section"),
            std::string::npos) << error_of("mapping: {dir: map, lidar: lidar0}\n");
  EXPECT_NE(error_of("mapping: {dir: map, pose: truth, lidar: depth0}\n").find("'depth0' is a d435i device, not rplidar"),
            std::string::npos);
  EXPECT_NE(error_of("mapping: {dir: map, pose: truth, depth: cam9}\n").find("mapping.depth: no device named 'cam9'"),
            std::string::npos);
  EXPECT_NE(error_of("mapping: {dir: map, pose: truth}\n").find("names no device to map from"), std::string::npos);
  EXPECT_NE(error_of("mapping: {dir: map, pose: truth, lidar: lidar0, export: {to: x, layers: [ortho-png]}}\n")
                .find("mapping.export.layers: unknown layer 'ortho-png'"),
            std::string::npos);
  EXPECT_NE(error_of("mapping: {dir: map, pose: truth, lidar: lidar0, budget_mib: 2}\n").find("mapping.budget_mib"),
            std::string::npos);
}

}  // namespace
}  // namespace strata::apps

// strata export MAPDIR --to DIR [--layers LIST] [--min-zoom Z] [--max-height-error M] [--max-mesh-vertices N]:
// writes a flushed map directory's layers in standard formats: occupancy as PGM + YAML (ROS map_server),
// the DSM as a PLY point cloud (mapper/map_export.hpp), as a LAS 1.4 point cloud and as a textured OBJ
// mesh (in UTM for an anchored map, else in the map frame), and, for a map with a geodetic anchor, the
// DSM and orthophoto as Cloud-Optimized GeoTIFFs in UTM and the orthophoto as XYZ web tiles and MBTiles
// (mapper/export/*.hpp). Exit code 0 on success, 1 when the map or an output fails, 2 on usage errors.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "strata/apps/progress_bar.hpp"
#include "strata/mapper/export/geotiff_export.hpp"
#include "strata/mapper/export/las_export.hpp"
#include "strata/mapper/export/mesh_export.hpp"
#include "strata/mapper/export/web_tiles_export.hpp"
#include "strata/mapper/map_export.hpp"

namespace strata::cli {

namespace {

int usage(FILE* out) {
  std::fputs(
      "usage: strata export MAPDIR --to DIR [--layers LIST] [--min-zoom Z] [--max-height-error M] [--max-mesh-vertices N]\n"
      "Exports a map directory written by the mapper (its tiles and map.txt):\n"
      "  occupancy   DIR/occupancy.pgm + occupancy.yaml (ROS map_server: 0 occupied, 254 free, 205 unknown)\n"
      "  dsm         DIR/dsm.ply (one vertex per observed cell, double precision, map frame, with colour)\n"
      "  las         DIR/points.las (LAS 1.4, one point per observed cell with colour; UTM + ellipsoidal height\n"
      "              and its EPSG code when the map has an anchor, else the map frame)\n"
      "  mesh        DIR/mesh.obj + mesh.mtl + mesh_texture.png + mesh.origin.txt (+ mesh.prj): the DSM as a\n"
      "              Delaunay mesh simplified by height error, textured with the orthophoto, relative to an origin\n"
      "  dsm-tif     DIR/dsm.tif (Cloud-Optimized GeoTIFF, UTM, Float32 WGS84 ellipsoidal heights, NaN nodata)\n"
      "  ortho-tif   DIR/ortho.tif (Cloud-Optimized GeoTIFF, UTM, RGB + alpha)\n"
      "  xyz         DIR/tiles/z/x/y.png (Web Mercator tiles of the orthophoto, 256 px, y from the north)\n"
      "  mbtiles     DIR/ortho.mbtiles (the same tiles in MBTiles 1.3)\n"
      "LIST is comma-separated. Default: every layer the map can give; dsm-tif, ortho-tif, xyz and mbtiles\n"
      "need a geodetic anchor in the map's map.txt and a build with GDAL (and SQLite for mbtiles); without\n"
      "GDAL the mesh has no texture.\n"
      "--min-zoom Z: the shallowest web tile zoom (default: six above the deepest, not below 0).\n"
      "--max-height-error M: the mesh's largest vertical error in metres (default: twice the DSM cells'\n"
      "  median standard deviation, at least 0.01).\n"
      "--max-mesh-vertices N: stop refining the mesh at N vertices (default 2000000).\n",
      out);
  return out == stdout ? 0 : 2;
}

struct Layers {
  bool occupancy = false, dsm = false, las = false, mesh = false, dsm_tif = false, ortho_tif = false, xyz = false, mbtiles = false;
};

bool parse_layers(const std::string& list, Layers& l) {
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string layer = list.substr(start, comma - start);
    bool* flag = layer == "occupancy"   ? &l.occupancy
                 : layer == "dsm"       ? &l.dsm
                 : layer == "las"       ? &l.las
                 : layer == "mesh"      ? &l.mesh
                 : layer == "dsm-tif"   ? &l.dsm_tif
                 : layer == "ortho-tif" ? &l.ortho_tif
                 : layer == "xyz"       ? &l.xyz
                 : layer == "mbtiles"   ? &l.mbtiles
                                        : nullptr;
    if (flag == nullptr) {
      std::fprintf(stderr, "strata export: unknown layer '%s' (known: occupancy, dsm, las, mesh, dsm-tif, ortho-tif, xyz, mbtiles)\n", layer.c_str());
      return false;
    }
    *flag = true;
    start = comma + 1;
  }
  return true;
}

// The default: every layer this map and this build can give, saying which were left out and why.
Layers default_layers(const mapper::TileStore& store) {
  Layers l;
  l.occupancy = l.dsm = l.las = l.mesh = true;
  if (!mapper::mesh_texture_available()) std::printf("this build has no GDAL: the mesh is written without texture\n");
  if (!store.georeference()) {
    std::printf("map %s has no geodetic anchor: dsm-tif, ortho-tif, xyz and mbtiles skipped (local frame only)\n",
                store.directory().c_str());
    return l;
  }
  l.dsm_tif = l.ortho_tif = mapper::geotiff_export_available();
  l.xyz = mapper::web_tiles_export_available();
  l.mbtiles = mapper::mbtiles_export_available();
  if (!l.dsm_tif) std::printf("this build has no GDAL: dsm-tif, ortho-tif and xyz skipped\n");
  if (!l.mbtiles) std::printf("this build has no GDAL or no SQLite: mbtiles skipped\n");
  return l;
}

// Runs one export under a progress bar; prints its report line or its error.
template <typename Fn, typename Print>
bool run(const char* what, Fn&& export_fn, Print&& print) {
  auto report = [&] {
    apps::ProgressBar bar(what);  // drawn only on a terminal; finished when it goes out of scope
    return export_fn([&](std::size_t done, std::size_t total) { bar.update(static_cast<double>(done) / static_cast<double>(total)); });
  }();
  if (!report.ok()) {
    std::fprintf(stderr, "strata export: %s\n", report.error().message.c_str());
    return false;
  }
  print(report.value());
  return true;
}

void print_map_report(const char* what, const mapper::ExportReport& r) {
  std::printf("%s: %zu tiles (%zu damaged, exported as unknown)", what, r.tiles, r.tiles_damaged);
  if (r.width_px > 0) std::printf(", %zu x %zu px, %zu occupied, %zu free cells", r.width_px, r.height_px, r.occupied_cells, r.free_cells);
  if (r.points > 0) std::printf(", %zu points", r.points);
  std::printf("\n");
}

void print_las_report(const char* what, const mapper::LasReport& r) {
  std::printf("%s: %zu tiles (%zu damaged, left out), %zu points in %s\n", what, r.tiles, r.tiles_damaged, r.points,
              r.epsg != 0 ? ("EPSG:" + std::to_string(r.epsg)).c_str() : "the map frame (no CRS)");
}

void print_mesh_report(const char* what, const mapper::MeshReport& r) {
  std::printf("%s: %zu tiles (%zu damaged, left as holes), %zu vertices, %zu triangles, vertical error %.3f m (tolerance %.3f m%s)",
              what, r.tiles, r.tiles_damaged, r.vertices, r.triangles, r.height_error_m, r.max_height_error_m,
              r.reached_tolerance ? "" : ", not reached: vertex limit");
  if (r.uncovered_cells > 0) std::printf(", %zu isolated observed cells left out", r.uncovered_cells);
  if (r.texture_width_px > 0) {
    std::printf(", texture %d x %d px (%d cell%s a pixel)", r.texture_width_px, r.texture_height_px, r.cells_per_texel,
                r.cells_per_texel == 1 ? "" : "s");
  } else {
    std::printf(", no texture (no GDAL)");
  }
  std::printf(", origin %.0f %.0f %.0f in %s\n", r.origin_m[0], r.origin_m[1], r.origin_m[2],
              r.epsg != 0 ? ("EPSG:" + std::to_string(r.epsg)).c_str() : "the map frame");
}

void print_geotiff_report(const char* what, const mapper::GeoTiffReport& r) {
  std::printf("%s: %zu tiles (%zu damaged, exported as nodata), %zu x %zu px in EPSG:%d, %zu with data\n", what, r.tiles,
              r.tiles_damaged, r.width_px, r.height_px, r.epsg, r.valid_px);
}

void print_web_report(const char* what, const mapper::WebTilesReport& r) {
  std::printf("%s: %zu tiles (%zu damaged, left transparent), zoom %d-%d, %zu web tiles\n", what, r.tiles, r.tiles_damaged, r.min_zoom,
              r.max_zoom, r.tiles_written);
}

}  // namespace

int cmd_export(int argc, char** argv) {
  std::string map_dir, to_dir, layer_list;
  mapper::WebTilesConfig web;
  mapper::MeshConfig mesh;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") return usage(stdout);
    if ((arg == "--to" || arg == "--layers") && i + 1 < argc) {
      (arg == "--to" ? to_dir : layer_list) = argv[++i];
    } else if (arg == "--min-zoom" && i + 1 < argc) {
      char* end = nullptr;
      const long z = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || end == argv[i] || z < 0 || z > 23) {
        std::fprintf(stderr, "strata export: --min-zoom wants a zoom from 0 to 23, not '%s'\n", argv[i]);
        return 2;
      }
      web.min_zoom = static_cast<int>(z);
    } else if (arg == "--max-height-error" && i + 1 < argc) {
      char* end = nullptr;
      const double m = std::strtod(argv[++i], &end);
      if (*end != '\0' || end == argv[i] || !(m > 0.0 && m < 1000.0)) {
        std::fprintf(stderr, "strata export: --max-height-error wants metres above 0, not '%s'\n", argv[i]);
        return 2;
      }
      mesh.max_height_error_m = m;
    } else if (arg == "--max-mesh-vertices" && i + 1 < argc) {
      char* end = nullptr;
      const long long n = std::strtoll(argv[++i], &end, 10);
      if (*end != '\0' || end == argv[i] || n < 4 || n > 100'000'000) {
        std::fprintf(stderr, "strata export: --max-mesh-vertices wants a count from 4 to 100000000, not '%s'\n", argv[i]);
        return 2;
      }
      mesh.max_vertices = static_cast<std::size_t>(n);
    } else if (arg.rfind("--", 0) != 0 && map_dir.empty()) {
      map_dir = arg;
    } else {
      std::fprintf(stderr, "strata export: unexpected argument '%s'\n", arg.c_str());
      return usage(stderr);
    }
  }
  if (map_dir.empty() || to_dir.empty()) return usage(stderr);
  Layers layers;
  if (!layer_list.empty() && !parse_layers(layer_list, layers)) return 2;
  auto store = mapper::TileStore::open_existing(map_dir);
  if (!store.ok()) {
    std::fprintf(stderr, "strata export: %s\n", store.error().message.c_str());
    return 1;
  }
  mapper::TileStore& map = *store.value();
  if (layer_list.empty()) layers = default_layers(map);
  std::error_code ec;
  std::filesystem::create_directories(to_dir, ec);
  if (ec) {
    std::fprintf(stderr, "strata export: %s: cannot create: %s\n", to_dir.c_str(), ec.message().c_str());
    return 1;
  }
  const std::filesystem::path out(to_dir);
  using Progress = mapper::ExportProgress;
  bool ok = true;
  auto map_print = [](const char* what) { return [what](const mapper::ExportReport& r) { print_map_report(what, r); }; };
  auto las_print = [](const char* what) { return [what](const mapper::LasReport& r) { print_las_report(what, r); }; };
  auto mesh_print = [](const char* what) { return [what](const mapper::MeshReport& r) { print_mesh_report(what, r); }; };
  auto tif_print = [](const char* what) { return [what](const mapper::GeoTiffReport& r) { print_geotiff_report(what, r); }; };
  auto web_print = [](const char* what) { return [what](const mapper::WebTilesReport& r) { print_web_report(what, r); }; };
  if (ok && layers.occupancy)
    ok = run("occupancy", [&](const Progress& p) { return mapper::export_occupancy(map, out / "occupancy", p); }, map_print("occupancy"));
  if (ok && layers.dsm) ok = run("dsm", [&](const Progress& p) { return mapper::export_dsm_ply(map, out / "dsm.ply", p); }, map_print("dsm"));
  if (ok && layers.las)
    ok = run("las", [&](const Progress& p) { return mapper::export_dsm_las(map, out / "points.las", p); }, las_print("las"));
  if (ok && layers.mesh)
    ok = run("mesh", [&](const Progress& p) { return mapper::export_mesh(map, out / "mesh.obj", mesh, p); }, mesh_print("mesh"));
  if (ok && layers.dsm_tif)
    ok = run("dsm-tif", [&](const Progress& p) { return mapper::export_dsm_geotiff(map, out / "dsm.tif", p); }, tif_print("dsm-tif"));
  if (ok && layers.ortho_tif)
    ok = run("ortho-tif", [&](const Progress& p) { return mapper::export_ortho_geotiff(map, out / "ortho.tif", p); }, tif_print("ortho-tif"));
  if (ok && layers.xyz)
    ok = run("xyz", [&](const Progress& p) { return mapper::export_xyz_tiles(map, out / "tiles", web, p); }, web_print("xyz"));
  if (ok && layers.mbtiles)
    ok = run("mbtiles", [&](const Progress& p) { return mapper::export_mbtiles(map, out / "ortho.mbtiles", web, p); }, web_print("mbtiles"));
  // Damaged tiles were exported as unknown or nodata; say which and why.
  const auto& events = map.events();
  for (std::size_t k = 0; k < events.size(); ++k) std::fprintf(stderr, "strata export: warning: %s\n", map.describe(events[k]).c_str());
  return ok ? 0 : 1;
}

}  // namespace strata::cli

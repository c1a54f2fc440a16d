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
#include "strata/apps/map_exports.hpp"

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

}  // namespace

int cmd_export(int argc, char** argv) {
  std::string map_dir, to_dir, layer_list;
  apps::MapExportOptions options;
  mapper::WebTilesConfig& web = options.web;
  mapper::MeshConfig& mesh = options.mesh;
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
  apps::MapLayers layers;
  if (!layer_list.empty()) {
    std::vector<std::string> names;
    for (std::size_t start = 0; start <= layer_list.size();) {
      const std::size_t comma = std::min(layer_list.find(',', start), layer_list.size());
      names.push_back(layer_list.substr(start, comma - start));
      start = comma + 1;
    }
    std::string unknown;
    if (!apps::add_map_layers(names, layers, unknown)) {
      std::fprintf(stderr, "strata export: unknown layer '%s' (known: %s)\n", unknown.c_str(), apps::map_layer_names());
      return 2;
    }
  }
  auto store = mapper::TileStore::open_existing(map_dir);
  if (!store.ok()) {
    std::fprintf(stderr, "strata export: %s\n", store.error().message.c_str());
    return 1;
  }
  mapper::TileStore& map = *store.value();
  if (layer_list.empty()) layers = apps::default_map_layers(map, stdout);
  const std::vector<std::string> failures = apps::export_map_layers(map, to_dir, layers, options, stdout);
  for (const std::string& f : failures) std::fprintf(stderr, "strata export: %s\n", f.c_str());
  return failures.empty() ? 0 : 1;
}

}  // namespace strata::cli

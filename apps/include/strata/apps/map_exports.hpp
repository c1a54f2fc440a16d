#pragma once
// The map's exports by layer name, shared by `strata export` and the daemon's `mapping: {export:}` at
// shutdown: occupancy (PGM + YAML), dsm (PLY), las, mesh (OBJ), dsm-tif and ortho-tif (COG), xyz web
// tiles and mbtiles (mapper/map_export.hpp, mapper/export/*.hpp). Never on the run path: exports read
// the flushed tile store and allocate freely.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/mapper/export/mesh_export.hpp"
#include "strata/mapper/export/web_tiles_export.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::apps {

struct MapLayers {
  bool occupancy = false, dsm = false, las = false, mesh = false, dsm_tif = false, ortho_tif = false, xyz = false, mbtiles = false;
};

// The known layer names, comma-separated, for messages.
const char* map_layer_names();
// Sets the named layers; false (with the unknown name in `unknown`) for a name that is not one.
bool add_map_layers(const std::vector<std::string>& names, MapLayers& layers, std::string& unknown);
// Every layer this map and this build can give; what is left out and why goes to `out`.
MapLayers default_map_layers(const mapper::TileStore& store, std::FILE* out);

struct MapExportOptions {
  mapper::WebTilesConfig web;
  mapper::MeshConfig mesh;
};

// What the layers made hold, for reports (zero for a layer not made).
struct MapExportSummary {
  std::size_t mesh_vertices = 0, mesh_triangles = 0;
  std::size_t mesh_view_textured = 0, mesh_views = 0;  // triangles textured from source views, and the views
  std::size_t dsm_valid_px = 0, ortho_valid_px = 0;  // of the GeoTIFFs
  double pixel_area_m2 = 0.0;                         // of the GeoTIFFs' pixels
};

// Writes the layers into dir (created), a report line each to `out` and a progress bar on a terminal.
// A layer that fails does not stop the others; the failures are returned (empty: every layer made).
// Damaged tiles are warned about on stderr. `summary`, when given, gets the figures above.
std::vector<std::string> export_map_layers(mapper::TileStore& store, const std::filesystem::path& dir, const MapLayers& layers,
                                           const MapExportOptions& options, std::FILE* out, MapExportSummary* summary = nullptr);

}  // namespace strata::apps

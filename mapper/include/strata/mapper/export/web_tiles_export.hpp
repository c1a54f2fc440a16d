#pragma once
// The orthophoto as web map tiles (`strata export`): 256 x 256 PNG tiles (RGBA, transparent where no
// view coloured the map) in Web Mercator (EPSG:3857), either
//  - XYZ: DIR/z/x/y.png, y counted from the north (Leaflet, OpenLayers, QGIS "XYZ Tiles"), or
//  - MBTiles 1.3: one SQLite file, tile_row counted from the south (TMS), with the metadata name,
//    format, bounds, center, minzoom, maxzoom and type=overlay.
// The base (deepest) zoom is the first whose ground pixel at the map's latitude is no larger than
// the map's cell (at most 23); each pixel centre there goes lon/lat -> map frame (LocalCartesian, onto
// the DSM; exact at nodes at most 25.6 m apart and interpolated within 0.1 mm between) and the orthophoto
// is sampled bilinearly. PNGs are compressed at zlib level 4. Lower zooms are built from their four children
// (each pixel the average of the observed child pixels, alpha the share observed), never resampled
// from the map again. Tiles with no observed pixel are not written.
// Memory: the pyramid is walked depth first, so one tile per zoom level is held (256 KiB each) plus
// the map sampler's 8 tiles. A map without an anchor is refused (config_error).
#include <cstddef>
#include <filesystem>
#include <string>

#include "strata/core/status.hpp"
#include "strata/mapper/map_export.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::mapper {

struct WebTilesConfig {
  // The shallowest zoom written; negative: six levels above the base zoom (not below 0).
  int min_zoom = -1;
  std::string name = "strata orthophoto";  // MBTiles metadata `name`
};

struct WebTilesReport {
  std::size_t tiles = 0;
  std::size_t tiles_damaged = 0;  // map tiles reported by the store and left transparent
  int min_zoom = 0, max_zoom = 0;
  std::size_t tiles_written = 0;  // over every zoom
  double west_deg = 0.0, south_deg = 0.0, east_deg = 0.0, north_deg = 0.0;  // the map's bounds
};

// False in a build without GDAL (PNG) or, for MBTiles, without SQLite; the exports then fail saying so.
bool web_tiles_export_available();
bool mbtiles_export_available();

// Writes dir/<z>/<x>/<y>.png; dir is replaced (written beside it, then swapped in).
core::InitResult<WebTilesReport> export_xyz_tiles(TileStore& store, const std::filesystem::path& dir, const WebTilesConfig& config = {},
                                                  const ExportProgress& progress = {});
core::InitResult<WebTilesReport> export_mbtiles(TileStore& store, const std::filesystem::path& mbtiles_path,
                                                const WebTilesConfig& config = {}, const ExportProgress& progress = {});

}  // namespace strata::mapper

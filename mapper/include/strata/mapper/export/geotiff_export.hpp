#pragma once
// Cloud-Optimized GeoTIFF exports of a map directory (`strata export`), for GIS tools:
//  - the DSM: Float32, NaN nodata, values are WGS84 ellipsoidal heights in metres (not above the geoid:
//    each cell's map-frame point is converted with LocalCartesian::Reverse, which also removes the
//    map frame's d^2/2R drop below the tangent plane);
//  - the orthophoto: RGB plus an alpha band, alpha 0 where no view ever coloured the cell.
// Both are in the UTM zone of the map's anchor (EPSG 326zz north, 327zz south), one pixel per map cell,
// PixelIsArea with the geotransform at the outer corner of the top-left pixel. The map grid is
// rotated against the UTM grid by the meridian convergence, so every output pixel centre is taken
// UTM -> WGS84 -> map frame and sampled there (DSM bilinear where all four neighbouring cells are
// observed, else the cell containing the point, else nodata; orthophoto bilinear over coloured cells).
// The vertical through each pixel centre is computed exactly at nodes at most 25.6 m apart (each
// 256 px block's corners at 0.1 m) and interpolated bilinearly between: within 0.1 mm of the exact
// transform (measured: 0.026 mm at worst).
// A map without an anchor cannot be georeferenced: the export refuses it (config_error).
//
// Memory: tiles are read into an 8-tile cache and the output is sampled in 256 x 256 blocks into a
// temporary tiled GeoTIFF beside the output, from which GDAL's COG driver writes the file with its
// overviews; GDAL's block cache (GDAL_CACHEMAX) bounds the rest. Disk: the temporary file (ZSTD, about
// a quarter of the raw raster) plus the COG driver's uncompressed overview scratch (a third of the raw
// raster); both are removed.
#include <cstddef>
#include <filesystem>

#include "strata/core/status.hpp"
#include "strata/mapper/map_export.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::mapper {

struct GeoTiffReport {
  std::size_t tiles = 0;
  std::size_t tiles_damaged = 0;  // reported by the store and exported as nodata
  std::size_t width_px = 0, height_px = 0;
  std::size_t valid_px = 0;       // pixels with a value (DSM) or alpha 255 (orthophoto)
  int epsg = 0;
};

// False in a build without GDAL, where the exports below fail with a message saying so.
bool geotiff_export_available();

core::InitResult<GeoTiffReport> export_dsm_geotiff(TileStore& store, const std::filesystem::path& tif_path,
                                                   const ExportProgress& progress = {});
core::InitResult<GeoTiffReport> export_ortho_geotiff(TileStore& store, const std::filesystem::path& tif_path,
                                                     const ExportProgress& progress = {});

}  // namespace strata::mapper

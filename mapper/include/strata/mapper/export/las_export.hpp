#pragma once
// The DSM as a LAS 1.4 point cloud (`strata export`, layer `las`), for CloudCompare, QGIS, PDAL and
// LAStools: one point per observed cell at its centre, point data record format 7 (coordinates as int32
// at 1 mm around offsets, RGB from the orthophoto scaled to 16 bits, 0 where no view coloured the cell).
//  - With a geodetic anchor: x, y are UTM easting and northing in the anchor's zone and hemisphere, z the
//    WGS84 ellipsoidal height (not above the geoid), each cell's map-frame point converted exactly
//    (LocalCartesian::Reverse, then the transverse Mercator projection); the CRS is an OGC WKT record
//    (EPSG 326zz or 327zz), as formats 6-10 require.
//  - Without one: the map frame (x east, y north, z up, metres) and no CRS record.
// Offsets are whole kilometres near the map's centre (for z the anchor's height, rounded), and
// the header's bounds those of the written points. Tiles are read one at a time and the points
// streamed, so memory is one tile whatever the map's size. Written by hand: LAS is a fixed binary
// layout (docs/dependencies.md).
#include <array>
#include <cstddef>
#include <filesystem>

#include "strata/core/status.hpp"
#include "strata/mapper/map_export.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::mapper {

struct LasReport {
  std::size_t tiles = 0;
  std::size_t tiles_damaged = 0;  // reported by the store and left out
  std::size_t points = 0;
  int epsg = 0;                   // 0: local frame, no CRS
  std::array<double, 3> min_m{}, max_m{};
};

core::InitResult<LasReport> export_dsm_las(TileStore& store, const std::filesystem::path& las_path, const ExportProgress& progress = {});

}  // namespace strata::mapper

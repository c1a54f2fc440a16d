# mapper: the tiled map (elevation/DSM, occupancy, orthophoto layers) in a fixed memory budget, with
# its crash-safe on-disk tile store and its exports. Depends on core only: poses arrive as Eigen
# transforms from the apps, which own the wiring from the estimator.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# GeographicLib (the geodetic anchor's UTM zone, the georeferenced exports): strata::geographiclib
# (cmake/StrataGeographicLib.cmake), which the export tests also use for their truth.

# GDAL (GeoTIFF/COG, PNG) and SQLite (MBTiles) are optional: the aarch64 cross build has neither for
# arm64, and there the GIS exports report that the build lacks them. The cross build looks only for an
# arm64 GDAL package config: FindGDAL would ask the build machine's gdal-config and find its amd64 library.
find_package(GDAL CONFIG QUIET)
if(NOT GDAL_FOUND AND NOT CMAKE_CROSSCOMPILING)
  find_package(GDAL QUIET)
endif()
find_package(SQLite3 QUIET)

set(strata_mapper_export_sources
  src/export/las_export.cpp
  src/export/las_writer.cpp
  src/export/map_projection.cpp
  src/export/map_sampler.cpp
  src/export/mesh_export.cpp
  src/export/obj_writer.cpp
  src/export/terrain_triangulation.cpp
  src/export/utm_grid.cpp
  src/export/utm_wkt.cpp)
set(strata_mapper_export_deps strata::geographiclib)
if(TARGET GDAL::GDAL)
  list(APPEND strata_mapper_export_sources
    src/export/gdal_support.cpp
    src/export/geotiff_export.cpp
    src/export/png_encoder.cpp
    src/export/texture_png.cpp
    src/export/thumbnail_export.cpp
    src/export/web_tile_pyramid.cpp
    src/export/xyz_tiles_export.cpp)
  list(APPEND strata_mapper_export_deps GDAL::GDAL)
  if(TARGET SQLite::SQLite3)
    list(APPEND strata_mapper_export_sources src/export/mbtiles_export.cpp)
    list(APPEND strata_mapper_export_deps SQLite::SQLite3)
  else()
    list(APPEND strata_mapper_export_sources src/export/without_mbtiles.cpp)
  endif()
else()
  list(APPEND strata_mapper_export_sources src/export/without_gdal.cpp src/export/without_mbtiles.cpp src/export/texture_png_none.cpp)
endif()
message(STATUS "mapper GIS exports: GDAL ${GDAL_FOUND}, SQLite ${SQLite3_FOUND}")
# For tests/mapper: the GIS export tests are added only where the exports can run.
if(TARGET GDAL::GDAL)
  set_property(GLOBAL PROPERTY STRATA_MAPPER_HAS_GDAL TRUE)
endif()

strata_add_module(mapper
  SOURCES
    src/geodetic_anchor.cpp
    src/map_export.cpp
    src/ortho_integration.cpp
    src/surface_interpolation.cpp
    src/tile.cpp
    src/tile_map.cpp
    src/tile_pool.cpp
    src/tile_store.cpp
    ${strata_mapper_export_sources}
  DEPS strata::core Eigen3::Eigen
  PRIVATE_DEPS ${strata_mapper_export_deps})

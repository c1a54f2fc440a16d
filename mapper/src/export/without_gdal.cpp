// A build without GDAL (the aarch64 cross build has no arm64 GDAL): the GIS exports exist and say why
// they cannot run.
#include "strata/mapper/export/geotiff_export.hpp"
#include "strata/mapper/export/thumbnail_export.hpp"
#include "strata/mapper/export/web_tiles_export.hpp"

namespace strata::mapper {

namespace {
core::InitError no_gdal(const std::filesystem::path& path) {
  return core::InitError{core::ErrorCode::unsupported,
                         "export " + path.string() + ": this build has no GDAL (GeoTIFF, PNG); rebuild with libgdal-dev installed"};
}
}  // namespace

bool geotiff_export_available() { return false; }
bool web_tiles_export_available() { return false; }

core::InitResult<GeoTiffReport> export_dsm_geotiff(TileStore&, const std::filesystem::path& tif_path, const ExportProgress&) {
  return no_gdal(tif_path);
}
core::InitResult<GeoTiffReport> export_ortho_geotiff(TileStore&, const std::filesystem::path& tif_path, const ExportProgress&) {
  return no_gdal(tif_path);
}
core::InitStatus export_thumbnail_png(const std::filesystem::path&, const std::filesystem::path& png_path, ThumbnailKind, int) {
  return no_gdal(png_path);
}
core::InitResult<WebTilesReport> export_xyz_tiles(TileStore&, const std::filesystem::path& dir, const WebTilesConfig&, const ExportProgress&) {
  return no_gdal(dir);
}

}  // namespace strata::mapper

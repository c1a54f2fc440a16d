// A build without SQLite or GDAL: export_mbtiles exists and says why it cannot run.
#include "strata/mapper/export/web_tiles_export.hpp"

namespace strata::mapper {

bool mbtiles_export_available() { return false; }

core::InitResult<WebTilesReport> export_mbtiles(TileStore&, const std::filesystem::path& path, const WebTilesConfig&, const ExportProgress&) {
  return core::InitError{core::ErrorCode::unsupported, "export " + path.string() +
                                                           ": this build has no GDAL or no SQLite (MBTiles needs both); rebuild with "
                                                           "libgdal-dev and libsqlite3-dev installed"};
}

}  // namespace strata::mapper

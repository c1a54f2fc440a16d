#pragma once
// A small PNG preview of an exported GeoTIFF for reports: the orthophoto as it is (RGB with its alpha),
// the DSM stretched to grey over mean +/- 3 standard deviations of its valid cells (nodata transparent).
// At most max_edge_px on the longer side. Through GDAL, so a build without it says so.
#include <filesystem>

#include "strata/core/status.hpp"

namespace strata::mapper {

enum class ThumbnailKind { orthophoto, elevation };

core::InitStatus export_thumbnail_png(const std::filesystem::path& tif_path, const std::filesystem::path& png_path,
                                      ThumbnailKind kind, int max_edge_px = 800);

}  // namespace strata::mapper

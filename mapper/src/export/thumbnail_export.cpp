#include "strata/mapper/export/thumbnail_export.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <gdal_utils.h>

#include "gdal_support.hpp"

namespace strata::mapper {

core::InitStatus export_thumbnail_png(const std::filesystem::path& tif_path, const std::filesystem::path& png_path,
                                      ThumbnailKind kind, int max_edge_px) {
  exporting::register_gdal_drivers();
  exporting::GdalErrorCapture errors;
  const auto fail = [&](const std::string& what) {
    return core::InitError{core::ErrorCode::io_error, "thumbnail " + png_path.string() + ": " + what + ": " + errors.last_error()};
  };
  std::unique_ptr<GDALDataset> source(GDALDataset::Open(tif_path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!source) return fail("cannot open " + tif_path.string());
  const int w = source->GetRasterXSize(), h = source->GetRasterYSize();
  if (w <= 0 || h <= 0 || max_edge_px <= 0) return fail("empty raster");
  const double shrink = std::max(1.0, static_cast<double>(std::max(w, h)) / max_edge_px);
  std::vector<std::string> args{"-of", "PNG", "-outsize", std::to_string(std::max(1, static_cast<int>(w / shrink))),
                                std::to_string(std::max(1, static_cast<int>(h / shrink))), "-r", "average"};
  if (kind == ThumbnailKind::elevation) {
    double minimum = 0.0, maximum = 0.0, mean = 0.0, sigma = 0.0;
    if (source->GetRasterBand(1)->ComputeStatistics(TRUE, &minimum, &maximum, &mean, &sigma, nullptr, nullptr) != CE_None) {
      return fail("no valid DSM cell in " + tif_path.string());
    }
    // Grey 1..255 over mean -/+ 3 sigma; 0 is nodata, written as transparent.
    const double low = std::max(minimum, mean - 3.0 * sigma), high = std::min(maximum, mean + 3.0 * sigma);
    args.insert(args.end(), {"-ot", "Byte", "-scale", std::to_string(low), std::to_string(high > low ? high : low + 1.0), "1", "255",
                             "-a_nodata", "0"});
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::unique_ptr<GDALTranslateOptions, decltype(&GDALTranslateOptionsFree)> options(GDALTranslateOptionsNew(argv.data(), nullptr),
                                                                                    GDALTranslateOptionsFree);
  if (!options) return fail("bad translate options");
  CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", "NO");  // no .aux.xml beside the PNG
  int usage_error = 0;
  GDALDatasetH out = GDALTranslate(png_path.c_str(), GDALDataset::ToHandle(source.get()), options.get(), &usage_error);
  CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
  if (out == nullptr) return fail("GDAL could not write it");
  GDALClose(out);
  return core::Ok{};
}

}  // namespace strata::mapper

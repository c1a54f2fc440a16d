#include "strata/mapper/export/geotiff_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "block_verticals.hpp"
#include "gdal_support.hpp"
#include "map_projection.hpp"
#include "map_sampler.hpp"
#include "surface_point.hpp"
#include "utm_grid.hpp"

namespace strata::mapper {

namespace {

using exporting::GdalErrorCapture;
using exporting::MapProjection;
using exporting::MapSampler;
using exporting::UtmRaster;

constexpr int kBlockPx = 256;

struct DatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

enum class Layer { dsm, ortho };

core::InitError failure(const std::filesystem::path& path, const std::string& what) {
  return core::InitError{core::ErrorCode::io_error, "export " + path.string() + ": " + what};
}

struct ProgressRelay {
  const ExportProgress* progress;
  std::size_t done, span, total;
};

int CPL_STDCALL relay_progress(double complete, const char*, void* data) {
  const auto* r = static_cast<const ProgressRelay*>(data);
  if (*r->progress) (*r->progress)(r->done + static_cast<std::size_t>(complete * static_cast<double>(r->span)), r->total);
  return TRUE;
}

// Samples one block of the UTM raster: DSM heights (Float32) or RGBA.
class BlockSampler {
 public:
  BlockSampler(const MapProjection& projection, MapSampler& sampler, const UtmRaster& raster)
      : projection_(projection), sampler_(sampler), raster_(raster), node_step_px_(exporting::BlockVerticals::node_step_px(raster.pixel_m, kBlockPx)) {}

  std::size_t dsm(int col0, int row0, int w, int h, std::vector<float>& out) {
    const exporting::BlockVerticals verticals = block_verticals(col0, row0);
    std::size_t valid = 0;
    for (int r = 0; r < h; ++r) {
      verticals.row(r, std::span(row_verticals_).first(static_cast<std::size_t>(w)));
      double guess = projection_.georeference().anchor.height_m;
      for (int c = 0; c < w; ++c) {
        const exporting::SurfacePoint p = exporting::surface_point(row_verticals_[static_cast<std::size_t>(c)], sampler_, guess);
        float& v = out[static_cast<std::size_t>(r * w + c)];
        v = std::numeric_limits<float>::quiet_NaN();
        if (std::isnan(p.z_m)) continue;
        v = static_cast<float>(p.height_m);
        guess = p.height_m;
        ++valid;
      }
    }
    return valid;
  }

  std::size_t rgba(int col0, int row0, int w, int h, std::vector<std::uint8_t>& out) {
    const exporting::BlockVerticals verticals = block_verticals(col0, row0);
    std::size_t valid = 0;
    for (int r = 0; r < h; ++r) {
      verticals.row(r, std::span(row_verticals_).first(static_cast<std::size_t>(w)));
      double guess = projection_.georeference().anchor.height_m;
      for (int c = 0; c < w; ++c) {
        const exporting::SurfacePoint p = exporting::surface_point(row_verticals_[static_cast<std::size_t>(c)], sampler_, guess);
        if (!std::isnan(p.z_m)) guess = p.height_m;
        std::uint8_t* px = &out[4 * static_cast<std::size_t>(r * w + c)];
        std::array<std::uint8_t, 3> rgb{};
        const bool coloured = sampler_.colour(p.x_m, p.y_m, rgb);
        px[0] = rgb[0];
        px[1] = rgb[1];
        px[2] = rgb[2];
        px[3] = coloured ? 255 : 0;
        valid += coloured ? 1 : 0;
      }
    }
    return valid;
  }

 private:
  // Exact every node_step_px_ pixels from the block's first pixel centre to kBlockPx further right and
  // down (past the raster's edge for its last blocks), interpolated in between.
  exporting::BlockVerticals block_verticals(int col0, int row0) const {
    return exporting::BlockVerticals(projection_, kBlockPx, node_step_px_, [&](int c, int r, double& lat, double& lon) {
      projection_.geodetic_from_utm(raster_.easting_m(col0 + c), raster_.northing_m(row0 + r), lat, lon);
    });
  }

  const MapProjection& projection_;
  MapSampler& sampler_;
  const UtmRaster& raster_;
  int node_step_px_;
  std::vector<exporting::Vertical> row_verticals_ = std::vector<exporting::Vertical>(kBlockPx);
};

core::InitResult<GeoTiffReport> export_geotiff(TileStore& store, const std::filesystem::path& path, Layer layer,
                                               const ExportProgress& progress) {
  if (!store.georeference()) {
    return core::InitError{core::ErrorCode::config_error,
                           "export " + path.string() + ": the map " + store.directory().string() +
                               " has no geodetic anchor in its map.txt, so it cannot be georeferenced (a GeoTIFF without a "
                               "CRS would be misplaced by GIS tools); export the local-frame layers (occupancy, dsm) instead"};
  }
  MapSampler sampler(store);
  if (sampler.tiles() == 0) return core::InitError{core::ErrorCode::not_found, "export " + store.directory().string() + ": the map has no tiles"};
  const MapProjection projection(*store.georeference());
  const UtmRaster raster = exporting::utm_raster_covering(projection, sampler.bounds(), store.geometry().resolution_m);

  exporting::register_gdal_drivers();
  GdalErrorCapture errors;
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
  if (gtiff == nullptr || cog == nullptr) return failure(path, "this GDAL has no GTiff or COG driver");

  const bool dsm = layer == Layer::dsm;
  const int bands = dsm ? 1 : 4;
  const GDALDataType type = dsm ? GDT_Float32 : GDT_Byte;
  // The raster is sampled block by block into a tiled scratch GeoTIFF, which the COG driver (CreateCopy
  // only) turns into the output: memory stays a block, not the whole raster.
  const std::filesystem::path scratch = path.string() + ".scratch.tif";
  const std::filesystem::path partial = path.string() + ".part";
  CPLStringList scratch_options;
  scratch_options.SetNameValue("TILED", "YES");
  scratch_options.SetNameValue("BLOCKXSIZE", "256");
  scratch_options.SetNameValue("BLOCKYSIZE", "256");
  // ZSTD level 1: on a 5 000 px orthophoto half the time of DEFLATE level 1 to write, less to read back,
  // for a file 9 % larger (still a quarter of the raw raster).
  scratch_options.SetNameValue("COMPRESS", "ZSTD");
  scratch_options.SetNameValue("ZSTD_LEVEL", "1");
  scratch_options.SetNameValue("BIGTIFF", "IF_SAFER");
  if (!dsm) {
    scratch_options.SetNameValue("PHOTOMETRIC", "RGB");
    scratch_options.SetNameValue("ALPHA", "YES");
    scratch_options.SetNameValue("INTERLEAVE", "PIXEL");
  }
  Dataset ds(gtiff->Create(scratch.c_str(), raster.width_px, raster.height_px, bands, type, scratch_options.List()));
  if (!ds) return failure(scratch, "cannot create: " + errors.last_error());
  auto discard = [&](const std::string& what) {
    ds.reset();
    std::error_code ec;
    std::filesystem::remove(scratch, ec);
    std::filesystem::remove(partial, ec);
    return failure(path, what);
  };

  const MapGeoreference& geo = *store.georeference();
  double transform[6] = {raster.x_ul_m, raster.pixel_m, 0.0, raster.y_ul_m, 0.0, -raster.pixel_m};
  OGRSpatialReference srs;
  if (ds->SetGeoTransform(transform) != CE_None || srs.importFromEPSG(geo.epsg()) != OGRERR_NONE || ds->SetSpatialRef(&srs) != CE_None) {
    return discard("cannot set the georeference (EPSG:" + std::to_string(geo.epsg()) + "): " + errors.last_error());
  }
  char anchor_text[128];
  std::snprintf(anchor_text, sizeof anchor_text, "%.9f %.9f %.3f", geo.anchor.latitude_deg, geo.anchor.longitude_deg, geo.anchor.height_m);
  ds->SetMetadataItem("STRATA_MAP_ANCHOR_LAT_LON_HEIGHT", anchor_text);
  if (dsm) {
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(std::numeric_limits<double>::quiet_NaN());
    band->SetDescription("height above the WGS84 ellipsoid");
    band->SetUnitType("m");
    ds->SetMetadataItem("VERTICAL_DATUM", "WGS84 ellipsoidal height (EPSG:4979), not above the geoid");
  } else {
    const GDALColorInterp interp[4] = {GCI_RedBand, GCI_GreenBand, GCI_BlueBand, GCI_AlphaBand};
    for (int b = 0; b < 4; ++b) ds->GetRasterBand(b + 1)->SetColorInterpretation(interp[b]);
  }

  GeoTiffReport report;
  report.width_px = static_cast<std::size_t>(raster.width_px);
  report.height_px = static_cast<std::size_t>(raster.height_px);
  report.epsg = geo.epsg();
  const std::size_t blocks_x = (report.width_px + kBlockPx - 1) / kBlockPx, blocks_y = (report.height_px + kBlockPx - 1) / kBlockPx;
  const std::size_t blocks = blocks_x * blocks_y, cog_span = std::max<std::size_t>(1, blocks / 4), total = blocks + cog_span;
  BlockSampler block_sampler(projection, sampler, raster);
  std::vector<float> heights(kBlockPx * kBlockPx);
  std::vector<std::uint8_t> rgba(4 * kBlockPx * kBlockPx);
  std::size_t done = 0;
  for (int row0 = 0; row0 < raster.height_px; row0 += kBlockPx) {
    for (int col0 = 0; col0 < raster.width_px; col0 += kBlockPx) {
      const int w = std::min(kBlockPx, raster.width_px - col0), h = std::min(kBlockPx, raster.height_px - row0);
      CPLErr written = CE_None;
      if (dsm) {
        report.valid_px += block_sampler.dsm(col0, row0, w, h, heights);
        written = ds->RasterIO(GF_Write, col0, row0, w, h, heights.data(), w, h, GDT_Float32, 1, nullptr, 0, 0, 0, nullptr);
      } else {
        report.valid_px += block_sampler.rgba(col0, row0, w, h, rgba);
        written = ds->RasterIO(GF_Write, col0, row0, w, h, rgba.data(), w, h, GDT_Byte, 4, nullptr, 4, 4 * static_cast<GSpacing>(w), 1,
                               nullptr);
      }
      if (written != CE_None) return discard("cannot write " + scratch.string() + ": " + errors.last_error());
      if (progress) progress(++done, total);
    }
  }
  ds->FlushCache();

  CPLStringList options;
  options.SetNameValue("BLOCKSIZE", "256");
  options.SetNameValue("COMPRESS", "DEFLATE");
  // Level 4, not GDAL's 6: on a 5 000 px survey orthophoto the COG copy takes 1.9 s instead of 3.2 s
  // (DEFLATE was 37 % of the export) for a file 3 % larger; on its DSM, under 2 % larger.
  options.SetNameValue("LEVEL", "4");
  options.SetNameValue("PREDICTOR", dsm ? "FLOATING_POINT" : "STANDARD");
  options.SetNameValue("BIGTIFF", "IF_SAFER");
  options.SetNameValue("OVERVIEWS", "AUTO");
  // Averages skip nodata (DSM) and weigh by alpha (orthophoto); cubic would smear NaN and edges.
  options.SetNameValue("OVERVIEW_RESAMPLING", "AVERAGE");
  ProgressRelay relay{&progress, blocks, cog_span, total};
  // The driver's temporary overview file uncompressed (GDAL's default is ZSTD): 0.4 s less on a 5 000 px
  // orthophoto for a short-lived file of a third of the raster's raw size. Thread-local, and only
  // for this copy.
  const std::string previous_tmp = CPLGetThreadLocalConfigOption("COG_TMP_COMPRESSION", "");
  CPLSetThreadLocalConfigOption("COG_TMP_COMPRESSION", "NONE");
  Dataset out(cog->CreateCopy(partial.c_str(), ds.get(), FALSE, options.List(), relay_progress, &relay));
  CPLSetThreadLocalConfigOption("COG_TMP_COMPRESSION", previous_tmp.empty() ? nullptr : previous_tmp.c_str());
  if (!out) return discard("COG driver: " + errors.last_error());
  out.reset();
  ds.reset();
  std::error_code ec;
  std::filesystem::remove(scratch, ec);
  std::filesystem::rename(partial, path, ec);
  if (ec) return discard("cannot rename " + partial.string() + ": " + ec.message());
  report.tiles = sampler.tiles();
  report.tiles_damaged = sampler.tiles_damaged();
  return report;
}

}  // namespace

bool geotiff_export_available() { return true; }

core::InitResult<GeoTiffReport> export_dsm_geotiff(TileStore& store, const std::filesystem::path& tif_path, const ExportProgress& progress) {
  return export_geotiff(store, tif_path, Layer::dsm, progress);
}

core::InitResult<GeoTiffReport> export_ortho_geotiff(TileStore& store, const std::filesystem::path& tif_path, const ExportProgress& progress) {
  return export_geotiff(store, tif_path, Layer::ortho, progress);
}

}  // namespace strata::mapper

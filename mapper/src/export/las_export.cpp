#include "strata/mapper/export/las_export.hpp"

#include <cmath>
#include <ctime>
#include <memory>
#include <optional>

#include "las_writer.hpp"
#include "map_projection.hpp"
#include "map_sampler.hpp"
#include "utm_wkt.hpp"

namespace strata::mapper {

namespace {

constexpr double kOffsetStep_m = 1000.0;

exporting::LasLayout layout_for(const std::optional<exporting::MapProjection>& projection, const exporting::EnuBox& box) {
  exporting::LasLayout layout;
  const double cx = 0.5 * (box.x_min_m + box.x_max_m), cy = 0.5 * (box.y_min_m + box.y_max_m);
  if (projection) {
    const exporting::Geodetic g = projection->geodetic_from_enu(cx, cy, 0.0);
    double e = 0.0, n = 0.0;
    projection->utm_from_geodetic(g.latitude_deg, g.longitude_deg, e, n);
    layout.offset_m = {std::floor(e / kOffsetStep_m) * kOffsetStep_m, std::floor(n / kOffsetStep_m) * kOffsetStep_m,
                       std::round(projection->georeference().anchor.height_m)};
    layout.wkt = exporting::utm_wkt(projection->georeference());
  } else {
    layout.offset_m = {std::floor(cx / kOffsetStep_m) * kOffsetStep_m, std::floor(cy / kOffsetStep_m) * kOffsetStep_m, 0.0};
  }
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  layout.creation_day_of_year = static_cast<std::uint16_t>(utc.tm_yday + 1);
  layout.creation_year = static_cast<std::uint16_t>(utc.tm_year + 1900);
  return layout;
}

}  // namespace

core::InitResult<LasReport> export_dsm_las(TileStore& store, const std::filesystem::path& las_path, const ExportProgress& progress) {
  exporting::MapSampler sampler(store, 0);  // for the keys and the box only: tiles are read here one at a time
  if (sampler.tiles() == 0)
    return core::InitError{core::ErrorCode::not_found, "export " + store.directory().string() + ": the map has no tiles"};
  const std::vector<TileKey> keys = store.list_tiles();
  std::optional<exporting::MapProjection> projection;
  if (store.georeference()) projection.emplace(*store.georeference());
  auto created = exporting::LasWriter::create(las_path, layout_for(projection, sampler.bounds()));
  if (!created.ok()) return created.error();
  exporting::LasWriter& writer = *created.value();

  LasReport report;
  report.tiles = keys.size();
  report.epsg = projection ? projection->georeference().epsg() : 0;
  const double res = store.geometry().resolution_m;
  auto tile = std::make_unique<Tile>();
  for (std::size_t n = 0; n < keys.size(); ++n) {
    if (store.read(keys[n], *tile) != TileLoad::loaded) {
      ++report.tiles_damaged;  // the store reported it
    } else {
      const CellIndex first = first_cell(keys[n]);
      for (int k = 0; k < kTileCellCount; ++k) {
        const auto c = static_cast<std::size_t>(k);
        if (tile->elevation.count[c] == 0) continue;
        double x = (static_cast<double>(first.i + k % kTileEdgeCells) + 0.5) * res;
        double y = (static_cast<double>(first.j + k / kTileEdgeCells) + 0.5) * res;
        double z = static_cast<double>(tile->elevation.height_m[c]);
        if (projection) {
          const exporting::Geodetic g = projection->geodetic_from_enu(x, y, z);
          projection->utm_from_geodetic(g.latitude_deg, g.longitude_deg, x, y);
          z = g.height_m;
        }
        if (!writer.add(x, y, z, {tile->ortho.rgb[3 * c], tile->ortho.rgb[3 * c + 1], tile->ortho.rgb[3 * c + 2]}))
          return core::InitError{core::ErrorCode::out_of_range,
                                 "export " + las_path.string() + ": a point lies more than 2147 km from the LAS offsets"};
      }
    }
    if (progress) progress(n + 1, keys.size());
  }
  auto summary = writer.finish();
  if (!summary.ok()) return summary.error();
  report.points = static_cast<std::size_t>(summary.value().points);
  report.min_m = summary.value().min_m;
  report.max_m = summary.value().max_m;
  return report;
}

}  // namespace strata::mapper

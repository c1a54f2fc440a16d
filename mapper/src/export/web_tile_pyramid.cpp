#include "web_tile_pyramid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "block_verticals.hpp"
#include "map_projection.hpp"
#include "map_sampler.hpp"
#include "png_encoder.hpp"
#include "surface_point.hpp"
#include "web_mercator.hpp"

namespace strata::mapper::exporting {

namespace {

constexpr std::size_t kTileBytes = 4 * kWebTilePx * kWebTilePx;

struct TileRange {
  int x_min = 0, x_max = -1, y_min = 0, y_max = -1;  // inclusive, at the base zoom
};

class PyramidRenderer {
 public:
  PyramidRenderer(const MapProjection& projection, MapSampler& sampler, WebTileSink& sink, int min_zoom, int base_zoom, TileRange base,
                  const ExportProgress& progress, std::size_t base_tiles)
      : projection_(projection),
        sampler_(sampler),
        sink_(sink),
        min_zoom_(min_zoom),
        base_zoom_(base_zoom),
        base_(base),
        progress_(progress),
        base_tiles_(base_tiles),
        node_step_px_(BlockVerticals::node_step_px(metres_per_pixel(base_zoom, projection.georeference().anchor.latitude_deg), kWebTilePx)),
        levels_(static_cast<std::size_t>(base_zoom - min_zoom + 1), std::vector<std::uint8_t>(kTileBytes)) {}

  // Renders tile (z, x, y) into its level's buffer and writes it if any pixel is observed; false with
  // error_ set on a write failure.
  bool render(int z, int x, int y, bool& observed) {
    const int shift = base_zoom_ - z;
    observed = false;
    // Outside the map's base-zoom tile range: nothing to draw.
    if ((x + 1) << shift <= base_.x_min || x << shift > base_.x_max || (y + 1) << shift <= base_.y_min || y << shift > base_.y_max) {
      return true;
    }
    std::vector<std::uint8_t>& out = levels_[static_cast<std::size_t>(z - min_zoom_)];
    if (z == base_zoom_) {
      observed = sample(x, y, out);
      if (progress_) progress_(++base_done_, base_tiles_);
    } else {
      std::fill(out.begin(), out.end(), 0);
      const std::vector<std::uint8_t>& child = levels_[static_cast<std::size_t>(z + 1 - min_zoom_)];
      for (int q = 0; q < 4; ++q) {
        bool child_observed = false;
        if (!render(z + 1, 2 * x + (q & 1), 2 * y + (q >> 1), child_observed)) return false;
        if (child_observed) downsample_into(child, q, out);
        observed = observed || child_observed;
      }
    }
    if (!observed) return true;
    if (!encode_png_tile(out, png_, error_)) {
      error_ = "PNG encoding: " + error_;
      return false;
    }
    if (!sink_.write(z, x, y, png_, error_)) return false;
    ++written_;
    return true;
  }

  const std::string& error() const { return error_; }
  std::size_t written() const { return written_; }

 private:
  bool sample(int tx, int ty, std::vector<std::uint8_t>& out) {
    // The verticals exactly every node_step_px_ pixels from the tile's first pixel centre to the next
    // tiles' first, interpolated in between.
    const BlockVerticals verticals(projection_, kWebTilePx, node_step_px_, [&](int c, int r, double& lat, double& lon) {
      lat = latitude_of_px(static_cast<double>(ty) * kWebTilePx + r + 0.5, base_zoom_);
      lon = longitude_of_px(static_cast<double>(tx) * kWebTilePx + c + 0.5, base_zoom_);
    });
    bool any = false;
    for (int py = 0; py < kWebTilePx; ++py) {
      verticals.row(py, row_verticals_);
      double guess = projection_.georeference().anchor.height_m;
      for (int px = 0; px < kWebTilePx; ++px) {
        const SurfacePoint p = surface_point(row_verticals_[static_cast<std::size_t>(px)], sampler_, guess);
        if (!std::isnan(p.z_m)) guess = p.height_m;
        std::uint8_t* o = &out[4 * static_cast<std::size_t>(py * kWebTilePx + px)];
        std::array<std::uint8_t, 3> rgb{};
        const bool coloured = sampler_.colour(p.x_m, p.y_m, rgb);
        o[0] = rgb[0];
        o[1] = rgb[1];
        o[2] = rgb[2];
        o[3] = coloured ? 255 : 0;
        any = any || coloured;
      }
    }
    return any;
  }

  // Child quadrant q (0 north-west, 1 north-east, 2 south-west, 3 south-east) into its quarter of the
  // parent: each parent pixel is the mean of the observed ones among its 2 x 2 child pixels, its alpha
  // the mean of theirs.
  static void downsample_into(const std::vector<std::uint8_t>& child, int q, std::vector<std::uint8_t>& parent) {
    constexpr int kHalf = kWebTilePx / 2;
    const int ox = (q & 1) * kHalf, oy = (q >> 1) * kHalf;
    for (int y = 0; y < kHalf; ++y) {
      for (int x = 0; x < kHalf; ++x) {
        std::array<unsigned, 3> sum{};
        unsigned alpha_sum = 0, observed = 0;
        for (int k = 0; k < 4; ++k) {
          const std::uint8_t* c = &child[4 * static_cast<std::size_t>((2 * y + (k >> 1)) * kWebTilePx + 2 * x + (k & 1))];
          alpha_sum += c[3];
          if (c[3] == 0) continue;
          for (std::size_t b = 0; b < 3; ++b) sum[b] += c[b];
          ++observed;
        }
        std::uint8_t* p = &parent[4 * static_cast<std::size_t>((oy + y) * kWebTilePx + ox + x)];
        if (observed == 0) continue;
        for (std::size_t b = 0; b < 3; ++b) p[b] = static_cast<std::uint8_t>((sum[b] + observed / 2) / observed);
        p[3] = static_cast<std::uint8_t>((alpha_sum + 2) / 4);
      }
    }
  }

  const MapProjection& projection_;
  MapSampler& sampler_;
  WebTileSink& sink_;
  int min_zoom_, base_zoom_;
  TileRange base_;
  const ExportProgress& progress_;
  std::size_t base_tiles_;
  std::size_t base_done_ = 0;
  int node_step_px_;
  std::vector<Vertical> row_verticals_ = std::vector<Vertical>(kWebTilePx);
  std::vector<std::vector<std::uint8_t>> levels_;  // one tile buffer per zoom level
  std::vector<std::uint8_t> png_;
  std::string error_;
  std::size_t written_ = 0;
};

}  // namespace

core::InitResult<WebTilesReport> render_web_tiles(TileStore& store, const WebTilesConfig& config, WebTileSink& sink,
                                                  const std::string& what, const ExportProgress& progress) {
  if (!store.georeference()) {
    return core::InitError{core::ErrorCode::config_error,
                           "export " + what + ": the map " + store.directory().string() +
                               " has no geodetic anchor in its map.txt, so it cannot be placed on a web map; export the "
                               "local-frame layers (occupancy, dsm) instead"};
  }
  MapSampler sampler(store);
  if (sampler.tiles() == 0) return core::InitError{core::ErrorCode::not_found, "export " + store.directory().string() + ": the map has no tiles"};
  const MapProjection projection(*store.georeference());

  // The map's geographic bounds: its box's edges walked through WGS84 at the anchor's height.
  WebTilesReport report;
  report.west_deg = report.south_deg = std::numeric_limits<double>::infinity();
  report.east_deg = report.north_deg = -std::numeric_limits<double>::infinity();
  const EnuBox box = sampler.bounds();
  constexpr int kSteps = 64;
  for (int s = 0; s <= kSteps; ++s) {
    const double f = static_cast<double>(s) / kSteps;
    const double x = box.x_min_m + f * (box.x_max_m - box.x_min_m), y = box.y_min_m + f * (box.y_max_m - box.y_min_m);
    for (const auto& [px, py] : {std::pair{x, box.y_min_m}, std::pair{x, box.y_max_m}, std::pair{box.x_min_m, y}, std::pair{box.x_max_m, y}}) {
      const Geodetic g = projection.geodetic_from_enu(px, py, 0.0);
      report.west_deg = std::min(report.west_deg, g.longitude_deg);
      report.east_deg = std::max(report.east_deg, g.longitude_deg);
      report.south_deg = std::min(report.south_deg, g.latitude_deg);
      report.north_deg = std::max(report.north_deg, g.latitude_deg);
    }
  }
  report.max_zoom = base_zoom_for(store.geometry().resolution_m, store.georeference()->anchor.latitude_deg);
  report.min_zoom = config.min_zoom >= 0 ? std::min(config.min_zoom, report.max_zoom) : std::max(0, report.max_zoom - 6);

  const int z = report.max_zoom;
  const int last = (1 << z) - 1;
  auto tile_index = [last](double global_px) { return std::clamp(static_cast<int>(std::floor(global_px / kWebTilePx)), 0, last); };
  const TileRange base{tile_index(global_px_x(report.west_deg, z)), tile_index(global_px_x(report.east_deg, z)),
                       tile_index(global_px_y(report.north_deg, z)), tile_index(global_px_y(report.south_deg, z))};
  const std::size_t base_tiles = static_cast<std::size_t>(base.x_max - base.x_min + 1) * static_cast<std::size_t>(base.y_max - base.y_min + 1);

  PyramidRenderer renderer(projection, sampler, sink, report.min_zoom, z, base, progress, base_tiles);
  const int shift = z - report.min_zoom;
  for (int y = base.y_min >> shift; y <= base.y_max >> shift; ++y) {
    for (int x = base.x_min >> shift; x <= base.x_max >> shift; ++x) {
      bool observed = false;
      if (!renderer.render(report.min_zoom, x, y, observed)) {
        return core::InitError{core::ErrorCode::io_error, "export " + what + ": " + renderer.error()};
      }
    }
  }
  report.tiles = sampler.tiles();
  report.tiles_damaged = sampler.tiles_damaged();
  report.tiles_written = renderer.written();
  return report;
}

}  // namespace strata::mapper::exporting

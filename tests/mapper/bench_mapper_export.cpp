// The resampling exports' speed on a synthetic anchored map (2 x 2 tiles at 0.1 m, 41 deg N, a tilted
// DSM plane and an orthophoto everywhere). BM_DsmBlockExactPerPixel is the baseline: one 256 x 256
// block of the UTM raster sampled the way the exports did before block_verticals.hpp (every pixel
// centre UTM -> WGS84, then per iteration LocalCartesian forward, the DSM, LocalCartesian reverse);
// BM_DsmBlockInterpolated samples the same block on interpolated verticals. Their ratio is the
// sampling's speed-up; BM_DsmGeoTiff and BM_OrthoGeoTiff are whole exports (sampling, scratch file,
// COG with overviews), and BM_XyzTiles the web tile pyramid with its PNG encoding.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "block_verticals.hpp"
#include "map_projection.hpp"
#include "map_sampler.hpp"
#include "strata/mapper/export/geotiff_export.hpp"
#include "strata/mapper/export/web_tiles_export.hpp"
#include "strata/mapper/tile_store.hpp"
#include "surface_point.hpp"
#include "utm_grid.hpp"

namespace strata::mapper {
namespace {

constexpr double kRes = 0.1;
constexpr int kBlockPx = 256;
constexpr GeodeticAnchor kAnchor{41.0346708, -83.3057253, 281.69};

std::filesystem::path bench_dir() { return std::filesystem::temp_directory_path() / "strata_bench_mapper_export"; }

// The map, written once per run: tiles (0..1, 0..1), z = 2 + 0.01 x - 0.02 y, a colour gradient.
TileStore& bench_store() {
  static std::unique_ptr<TileStore> store = [] {
    std::filesystem::remove_all(bench_dir());
    auto opened = std::move(TileStore::open(bench_dir() / "map", GridGeometry{kRes}, kAnchor)).value();
    auto tile = std::make_unique<Tile>();
    for (int ty = 0; ty < 2; ++ty) {
      for (int tx = 0; tx < 2; ++tx) {
        for (int r = 0; r < kTileEdgeCells; ++r) {
          for (int c = 0; c < kTileEdgeCells; ++c) {
            const auto k = static_cast<std::size_t>(r * kTileEdgeCells + c);
            const double x = (tx * kTileEdgeCells + c + 0.5) * kRes, y = (ty * kTileEdgeCells + r + 0.5) * kRes;
            tile->elevation.height_m[k] = static_cast<float>(2.0 + 0.01 * x - 0.02 * y);
            tile->elevation.variance_m2[k] = 0.01f;
            tile->elevation.count[k] = 1;
            tile->ortho.rgb[3 * k] = static_cast<std::uint8_t>(c);
            tile->ortho.rgb[3 * k + 1] = static_cast<std::uint8_t>(r);
            tile->ortho.rgb[3 * k + 2] = 128;
            tile->ortho.nadir_quality[k] = 230;
            tile->ortho.observations[k] = 1;
          }
        }
        if (!opened->write({tx, ty}, *tile).ok()) std::abort();
      }
    }
    return opened;
  }();
  return *store;
}

// The raster's block at the map's centre.
struct BlockSetup {
  exporting::MapProjection projection{*bench_store().georeference()};
  exporting::MapSampler sampler{bench_store()};
  exporting::UtmRaster raster = exporting::utm_raster_covering(projection, sampler.bounds(), kRes);
  int col0 = raster.width_px / 2 - kBlockPx / 2, row0 = raster.height_px / 2 - kBlockPx / 2;
  std::vector<float> out = std::vector<float>(kBlockPx * kBlockPx);
};

void BM_DsmBlockExactPerPixel(benchmark::State& state) {
  BlockSetup s;
  for (auto _ : state) {
    for (int r = 0; r < kBlockPx; ++r) {
      double guess = kAnchor.height_m;
      for (int c = 0; c < kBlockPx; ++c) {
        double lat = 0.0, lon = 0.0;
        s.projection.geodetic_from_utm(s.raster.easting_m(s.col0 + c), s.raster.northing_m(s.row0 + r), lat, lon);
        double height = std::nan("");
        for (int n = 0; n < 2; ++n) {
          double x = 0.0, y = 0.0, z_plane = 0.0;
          s.projection.enu_from_geodetic({lat, lon, guess}, x, y, z_plane);
          const double z = s.sampler.height_m(x, y);
          if (std::isnan(z)) break;
          height = s.projection.geodetic_from_enu(x, y, z).height_m;
          if (std::fabs(height - guess) < 0.001) break;
          guess = height;
        }
        s.out[static_cast<std::size_t>(r * kBlockPx + c)] = static_cast<float>(height);
      }
    }
    benchmark::DoNotOptimize(s.out.data());
  }
  state.SetItemsProcessed(state.iterations() * kBlockPx * kBlockPx);
}
BENCHMARK(BM_DsmBlockExactPerPixel)->Unit(benchmark::kMillisecond);

void BM_DsmBlockInterpolated(benchmark::State& state) {
  BlockSetup s;
  const int step = exporting::BlockVerticals::node_step_px(kRes, kBlockPx);
  for (auto _ : state) {
    const exporting::BlockVerticals verticals(s.projection, kBlockPx, step, [&](int c, int r, double& lat, double& lon) {
      s.projection.geodetic_from_utm(s.raster.easting_m(s.col0 + c), s.raster.northing_m(s.row0 + r), lat, lon);
    });
    for (int r = 0; r < kBlockPx; ++r) {
      double guess = kAnchor.height_m;
      for (int c = 0; c < kBlockPx; ++c) {
        const exporting::SurfacePoint p = exporting::surface_point(verticals.at(c, r), s.sampler, guess);
        if (!std::isnan(p.z_m)) guess = p.height_m;
        s.out[static_cast<std::size_t>(r * kBlockPx + c)] = static_cast<float>(p.height_m);
      }
    }
    benchmark::DoNotOptimize(s.out.data());
  }
  state.SetItemsProcessed(state.iterations() * kBlockPx * kBlockPx);
}
BENCHMARK(BM_DsmBlockInterpolated)->Unit(benchmark::kMillisecond);

template <typename Export>
void whole_export(benchmark::State& state, Export&& run) {
  std::size_t pixels = 0;
  for (auto _ : state) {
    auto report = run();
    if (!report.ok()) {
      state.SkipWithError(report.error().message.c_str());
      return;
    }
    pixels = report.value().width_px * report.value().height_px;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pixels));
}

void BM_DsmGeoTiff(benchmark::State& state) {
  whole_export(state, [] { return export_dsm_geotiff(bench_store(), bench_dir() / "dsm.tif"); });
}
BENCHMARK(BM_DsmGeoTiff)->Unit(benchmark::kMillisecond);

void BM_OrthoGeoTiff(benchmark::State& state) {
  whole_export(state, [] { return export_ortho_geotiff(bench_store(), bench_dir() / "ortho.tif"); });
}
BENCHMARK(BM_OrthoGeoTiff)->Unit(benchmark::kMillisecond);

void BM_XyzTiles(benchmark::State& state) {
  std::size_t tiles = 0;
  for (auto _ : state) {
    auto report = export_xyz_tiles(bench_store(), bench_dir() / "tiles");
    if (!report.ok()) {
      state.SkipWithError(report.error().message.c_str());
      return;
    }
    tiles = report.value().tiles_written;
  }
  state.counters["tiles_written"] = static_cast<double>(tiles);
}
BENCHMARK(BM_XyzTiles)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace strata::mapper

BENCHMARK_MAIN();

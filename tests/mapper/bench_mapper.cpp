// Mapper throughput against what the sensors deliver, on one core: an RPLIDAR A2 revolution (800
// rays, 8 k samples/s) into occupancy at 5 cm, and a D435i depth frame (848 x 480, 30 fps) into
// elevation and occupancy at 5 cm. The `headroom` counter is the processing rate over the sensor's
// rate; the issue asks for >= 5. Tiles are all resident (prefetched), as in steady flight.
// BM_DepthFrameMine is a frame rendered in the simulated coal-mine roadway (neighbouring pixels land in
// neighbouring cells, as in a real image); BM_DepthFrameRandom has every pixel at a random depth, the
// worst case for caches and for the run merging of consecutive pixels. BM_OrthoFrame drapes a 2 MP
// nadir gimbal frame (1920 x 1080, OpenREALM's 1500 px focal length, 100 m up) onto a DSM at 15 cm,
// against the camera's 2 frames/s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "strata/core/random.hpp"
#include "../sim/world/look_at.hpp"
#include "strata/mapper/tile_map.hpp"
#include "strata/sim/world/mine_world.hpp"

namespace strata::mapper {
namespace {

constexpr double kRes = 0.05;

struct BenchMap {
  std::unique_ptr<TileStore> store;
  std::unique_ptr<TileMap> map;
  BenchMap() {
    const auto dir = std::filesystem::temp_directory_path() / "strata_bench_mapper";
    std::filesystem::remove_all(dir);
    store = std::move(TileStore::open(dir, GridGeometry{kRes})).value();
    TileMapConfig config;
    config.grid = GridGeometry{kRes};
    config.pool.byte_budget = std::size_t{64} << 20;
    map = std::move(TileMap::create(config, *store)).value();
    map->prefetch_around(0.0, 0.0, 20.0);
    map->pool().service_io(1000);
    map->pool().poll();
  }
};

void BM_LidarRevolution(benchmark::State& state) {
  BenchMap m;
  constexpr int kRays = 800;
  std::vector<float> x(kRays), y(kRays);
  std::vector<std::uint8_t> hit(kRays, 1);
  core::Rng rng(1);
  for (int k = 0; k < kRays; ++k) {
    const double a = 2.0 * M_PI * k / kRays, r = rng.uniform(1.0, 12.0);
    x[static_cast<std::size_t>(k)] = static_cast<float>(r * std::cos(a));
    y[static_cast<std::size_t>(k)] = static_cast<float>(r * std::sin(a));
  }
  std::int64_t t = 0;
  for (auto _ : state) {
    m.map->integrate_rays({0.013, -0.021, x, y, hit}, core::Timestamp{t += 100'000'000});
  }
  state.SetItemsProcessed(state.iterations() * kRays);
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * kRays), benchmark::Counter::kIsRate);
  state.counters["headroom"] = benchmark::Counter(static_cast<double>(state.iterations() * kRays) / 8000.0, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarRevolution);

void integrate_frames(benchmark::State& state, const std::vector<std::uint16_t>& depth, int w, int h,
                      const Eigen::Isometry3d& T_map_camera, double x_m, double y_m) {
  BenchMap m;
  m.map->prefetch_around(x_m, y_m, 20.0);
  m.map->pool().service_io(1000);
  m.map->pool().poll();
  const DepthImageView image{w, h, w, 424.0, 424.0, 423.5, 239.5, 0.001, depth};
  std::int64_t t = 0;
  for (auto _ : state) m.map->integrate_depth(image, T_map_camera, core::Timestamp{t += 33'000'000});
  const double pixels = static_cast<double>(state.iterations()) * w * h;
  state.SetItemsProcessed(static_cast<std::int64_t>(pixels));
  state.counters["points_per_s"] = benchmark::Counter(pixels, benchmark::Counter::kIsRate);
  state.counters["headroom"] = benchmark::Counter(pixels / (w * h * 30.0), benchmark::Counter::kIsRate);
}

constexpr int kWidth = 848, kHeight = 480;

void BM_DepthFrameMine(benchmark::State& state) {
  static const auto mine = std::move(sim::world::MineWorld::create({}, 1)).value();
  Eigen::Vector3d p = mine->centreline_point(30.0);
  p.z() = 2.0;
  const Eigen::Isometry3d T_map_camera = sim::world::testing::look_level(p, mine->centreline_heading_rad(30.0));
  const sim::world::PinholeIntrinsics k;
  std::vector<float> depth_m(static_cast<std::size_t>(kWidth * kHeight));
  if (!mine->render_depth(T_map_camera, k, 10.0, {depth_m, {}}).ok()) {
    state.SkipWithError("render_depth failed");
    return;
  }
  std::vector<std::uint16_t> depth(depth_m.size());
  for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = static_cast<std::uint16_t>(std::lround(depth_m[i] * 1000.0f));
  integrate_frames(state, depth, kWidth, kHeight, T_map_camera, p.x(), p.y());
}
BENCHMARK(BM_DepthFrameMine)->Unit(benchmark::kMillisecond);

// A camera 1.5 m up looking along +x, every pixel at a random depth in [0.5, 8] m.
void BM_DepthFrameRandom(benchmark::State& state) {
  std::vector<std::uint16_t> depth(static_cast<std::size_t>(kWidth * kHeight));
  core::Rng rng(2);
  for (auto& d : depth) d = static_cast<std::uint16_t>(rng.uniform(500.0, 8000.0));
  Eigen::Isometry3d T_map_camera = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z forward = map x, camera x right = map -y, camera y down = map -z
  T_map_camera.linear() = R;
  T_map_camera.translation() = Eigen::Vector3d(0.0, 0.0, 1.5);
  integrate_frames(state, depth, kWidth, kHeight, T_map_camera, 0.0, 0.0);
}
BENCHMARK(BM_DepthFrameRandom)->Unit(benchmark::kMillisecond);

void BM_OrthoFrame(benchmark::State& state) {
  constexpr double kOrthoRes = 0.15, kHeight_m = 100.0;
  constexpr int kW = 1920, kH = 1080;
  const auto dir = std::filesystem::temp_directory_path() / "strata_bench_mapper_ortho";
  std::filesystem::remove_all(dir);
  auto store = std::move(TileStore::open(dir, GridGeometry{kOrthoRes})).value();
  TileMapConfig config;
  config.grid = GridGeometry{kOrthoRes};
  config.pool.byte_budget = std::size_t{64} << 20;
  auto map = std::move(TileMap::create(config, *store)).value();
  map->prefetch_around(0.0, 0.0, 90.0);
  map->pool().service_io(1000);
  map->pool().poll();
  // Gently rolling ground under the footprint (128 x 72 m), observed once.
  for (double y = -45.0; y <= 45.0; y += kOrthoRes) {
    for (double x = -70.0; x <= 70.0; x += kOrthoRes) {
      map->integrate_height(x, y, 0.5 * std::sin(0.05 * x) * std::cos(0.07 * y), 0.01, core::Timestamp{1});
    }
  }
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kW * kH * 3));
  core::Rng rng(3);
  for (auto& c : rgb) c = static_cast<std::uint8_t>(rng.uniform(0.0, 255.0));
  const ColorImageView image{kW, kH, kW * 3, rgb};
  PinholeCamera camera;
  camera.width_px = kW;
  camera.height_px = kH;
  camera.fx = camera.fy = 1500.0;
  camera.cx = (kW - 1) / 2.0;
  camera.cy = (kH - 1) / 2.0;
  camera.k1 = -0.05;
  Eigen::Isometry3d T_map_camera = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // nadir: camera x = map x, camera y (down the image) = map -y, z = map -z
  T_map_camera.linear() = R;
  T_map_camera.translation() = Eigen::Vector3d(0.0, 0.0, kHeight_m);
  std::int64_t t = 1;
  for (auto _ : state) map->integrate_ortho(image, camera, T_map_camera, core::Timestamp{t += 500'000'000});
  const double pixels = static_cast<double>(state.iterations()) * kW * kH;
  state.counters["pixels_per_s"] = benchmark::Counter(pixels, benchmark::Counter::kIsRate);
  state.counters["headroom"] = benchmark::Counter(pixels / (kW * kH * 2.0), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_OrthoFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace strata::mapper

BENCHMARK_MAIN();

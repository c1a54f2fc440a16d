// Replay through the drivers (issue 4: ≥ 20× faster than real time on one core). Setup records the
// built-in simulated default's devices at their full sizes (D435i 848×480 at 30 fps, gimbal camera
// 1920×1080 at 2 fps, RPLIDAR, BMI055 at 2 kHz, GNSS) for 10 simulated seconds with their device
// channels; each iteration replays that log through the same drivers on the replay backend, as
// `strata replay --as-fast-as-possible` does. The counter realtime_factor is simulated seconds per
// wall-clock second; the recording's own speed is measured alongside as the baseline.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>

#include "strata/apps/config.hpp"
#include "strata/apps/daemon.hpp"
#include "strata/apps/replay_session.hpp"

namespace {

using namespace strata;

constexpr double kSeconds = 10.0;

std::filesystem::path work_dir() {
  static const auto dir = std::filesystem::temp_directory_path() / ("strata_bench_replay_" + std::to_string(::getpid()));
  return dir;
}

std::string default_devices_yaml(const std::filesystem::path& out, const std::string& record) {
  return "backend: sim\noutput_dir: " + out.string() + "\nrun: {duration_s: " + std::to_string(kSeconds) +
         ", seed: 1}\nhealth: {period_ms: 1000, print: false}\n" + record +
         "devices:\n"
         "  - {name: lidar0, kind: rplidar, model: a2m8, mode: standard}\n"
         "  - {name: gnss0, kind: gnss, rate_hz: 5}\n"
         "  - {name: cam0, kind: gimbal, width: 1920, height: 1080, fps: 2}\n"
         "  - {name: imu0, kind: bmi055}\n"
         "  - {name: depth0, kind: d435i, width: 848, height: 480, fps: 30}\n";
}

double run(const apps::DaemonConfig& config) {
  auto daemon = apps::Daemon::create(config);
  if (!daemon.ok()) return -1.0;
  std::atomic<bool> stop{false};
  const auto start = std::chrono::steady_clock::now();
  auto summary = daemon.value()->run(stop);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!summary.ok()) return -1.0;
  return summary.value().ran_for.to_seconds() / wall_s;
}

const std::filesystem::path& recorded_log() {
  static const std::filesystem::path log = [] {
    const auto out = work_dir() / "rec";
    auto config = apps::parse_config(default_devices_yaml(out, "record: {path: rec.mcap}\n"), "bench_replay.yaml");
    if (config.ok()) run(config.value());
    return out / "rec.mcap";
  }();
  return log;
}

void BM_RecordSimDefault(benchmark::State& state) {
  double factor = 0.0;
  for (auto _ : state) {
    auto config = apps::parse_config(default_devices_yaml(work_dir() / "rec_bench", "record: {path: rec.mcap}\n"),
                                     "bench_replay.yaml");
    if (!config.ok()) {
      state.SkipWithError(config.error().message.c_str());
      return;
    }
    factor = run(config.value());
  }
  state.counters["realtime_factor"] = factor;
}
BENCHMARK(BM_RecordSimDefault)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ReplayThroughDrivers(benchmark::State& state) {
  const std::filesystem::path& log = recorded_log();
  auto devices = apps::recorded_devices(log);
  if (!devices.ok()) {
    state.SkipWithError(devices.error().message.c_str());
    return;
  }
  apps::DaemonConfig config;
  config.source = log;
  config.backend = apps::Backend::replay;
  config.output_dir = work_dir() / "replay";
  config.replay.log = log;
  config.health.print = false;
  config.devices = devices.value();
  double factor = 0.0;
  for (auto _ : state) factor = run(config);
  state.counters["realtime_factor"] = factor;
  state.counters["log_MiB"] = static_cast<double>(std::filesystem::file_size(log)) / (1024.0 * 1024.0);
}
BENCHMARK(BM_ReplayThroughDrivers)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove_all(work_dir());
  return 0;
}

// strata experiment mine [--seed N] [--duration S] [--out DIR] [--log LOG]: the PMC-SLAM experiment
// (002_… §5) on the simulated roadway: fly and record it (or take a log recorded so before), then
// navigate it with lidar, lidar + IMU and lidar + IMU + depth, and print each one's errors.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "strata/apps/mine_experiment.hpp"

namespace strata::cli {

namespace {

int usage(std::FILE* out) {
  std::fputs(
      "usage: strata experiment mine [--seed N] [--duration S] [--out DIR] [--log LOG]\n"
      "Flies the simulated mine roadway (200 m, A to B) with an IMU, an RPLIDAR A2 and a D435i and records\n"
      "it to DIR/mine.mcap (default DIR: experiment-mine), or takes LOG recorded so before; then navigates\n"
      "it three times, from the log's decoded samples, as the PMC-SLAM paper compares (its section 5):\n"
      "  lidar             planar scan matching only (height and tilt unknown)\n"
      "  lidar+imu         the delayed-horizon EKF on the IMU, scans de-skewed and levelled, matches fused\n"
      "  lidar+imu+depth   and the depth camera's height above the floor fused\n"
      "and prints position and attitude RMSE against the truth; DIR/<set>.tum holds each trajectory\n"
      "(strata eval ate --est DIR/lidar_imu_depth.tum --ref ... compares them further).\n"
      "--duration cuts the flight short (seconds; 0: the whole flight).\n",
      out);
  return out == stdout ? 0 : 2;
}

bool parse_number(const char* text, double& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && errno == 0 && std::isfinite(out) && out >= 0.0;
}

}  // namespace

int cmd_experiment(int argc, char** argv) {
  if (argc < 1 || std::strcmp(argv[0], "-h") == 0 || std::strcmp(argv[0], "--help") == 0) return usage(argc < 1 ? stderr : stdout);
  if (std::strcmp(argv[0], "mine") != 0) {
    std::fprintf(stderr, "strata experiment: unknown experiment '%s' (mine)\n", argv[0]);
    return 2;
  }
  std::filesystem::path out_dir = "experiment-mine", log;
  double duration_s = 0.0, seed = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string opt = argv[i];
    if (opt == "-h" || opt == "--help") return usage(stdout);
    if (i + 1 >= argc) {
      std::fprintf(stderr, "strata experiment: %s needs a value\n", opt.c_str());
      return usage(stderr);
    }
    const char* value = argv[++i];
    if (opt == "--out") {
      out_dir = value;
    } else if (opt == "--log") {
      log = value;
    } else if (opt == "--duration" && parse_number(value, duration_s)) {
    } else if (opt == "--seed" && parse_number(value, seed) && seed < 9.0e15 && seed == std::floor(seed)) {
    } else {
      std::fprintf(stderr, "strata experiment: bad option %s %s\n", opt.c_str(), value);
      return usage(stderr);
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "strata experiment: %s: cannot create: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  const apps::MineRig rig = apps::mine_rig();
  if (log.empty()) {
    log = out_dir / "mine.mcap";
    auto config = apps::parse_config(apps::mine_experiment_config_yaml(rig, log, static_cast<std::uint64_t>(seed), duration_s), "strata experiment");
    if (!config.ok()) {
      std::fprintf(stderr, "strata experiment: %s\n", config.error().message.c_str());
      return 1;
    }
    const std::optional<apps::RunSummary> run = run_with_progress(config.value(), "experiment");
    if (!run) return 1;
    if (run->record.drops != 0 || run->record.write_errors != 0 || !run->record.closed) {
      std::fprintf(stderr, "strata experiment: the recording of %s lost messages\n", log.c_str());
      return 1;
    }
  }
  auto result = apps::run_mine_experiment(log, rig, out_dir);
  if (!result.ok()) {
    std::fprintf(stderr, "strata experiment: %s\n", result.error().message.c_str());
    return 1;
  }
  const apps::MineExperiment& e = result.value();
  for (const std::string& d : e.damage) std::fprintf(stderr, "strata experiment: %s\n", d.c_str());
  std::printf("mine roadway: %.1f s, %.1f m flown (%s)\n", e.flight_s, e.path_m, log.c_str());
  std::printf("%-16s %9s %9s %9s %9s %10s %8s %8s %8s %8s\n", "sensors", "pos RMSE", "horiz", "vert", "final", "att RMSE", "roll", "pitch",
              "yaw", "matched");
  for (const apps::MineRunResult& r : e.runs) {
    std::printf("%-16s %8.3fm %8.3fm %8.3fm %8.3fm %9.3f° %7.3f° %7.3f° %7.3f° %8llu\n", apps::to_string(r.sensors), r.position_rmse_m,
                r.horizontal_rmse_m, r.vertical_rmse_m, r.final_error_m, r.attitude_rmse_deg, r.roll_rmse_deg, r.pitch_rmse_deg,
                r.yaw_rmse_deg, static_cast<unsigned long long>(r.counters.scans_matched));
  }
  const apps::MineRunResult& full = e.runs.back();
  const auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  std::printf("full fusion: %llu scans (%llu fused, %llu gated), %llu depth frames (%llu heights fused, %llu gated, %llu frames without floor), "
              "%llu off-level returns dropped\n",
              u(full.counters.scans), u(full.counters.scans_fused), u(full.counters.scans_gated), u(full.counters.depth_frames),
              u(full.counters.heights_fused), u(full.counters.heights_gated), u(full.counters.depth.no_floor), u(full.counters.scan_points.off_level));
  return e.undecodable == 0 ? 0 : 1;
}

}  // namespace strata::cli

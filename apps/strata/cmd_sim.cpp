// strata sim WORLD [--flight NAME] --out LOG [--seed N] [--duration S] [--print-config]: flies a
// simulated flight through a seeded world with the sensors that world calls for, every device an
// emulator behind the software HAL driven by the real drivers, and records everything (decoded
// channels, device channels and /truth/pose) into one MCAP log. The same seed gives the same log.
// strata sim field [--flight survey-H] --images DIR [--seed N] [--frames N]: the survey's photos as
// a folder of geotagged JPEGs instead (apps/sim_survey_images.hpp).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "strata/apps/config.hpp"
#include "strata/apps/daemon.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/apps/sim_survey_images.hpp"

namespace strata::cli {

namespace {

int usage(FILE* out) {
  std::fputs("usage: strata sim WORLD [--flight NAME] --out LOG [--seed N] [--duration S] [--print-config]\n"
             "       strata sim field [--flight survey-H] --images DIR [--seed N] [--frames N]\n"
             "Flies a simulated flight and records it (docs/simulation.md):\n"
             "  mine    roadway (default), hover       IMU + RPLIDAR + D435i, GPS-denied\n"
             "  field   survey-100 (default), survey-80, survey-120, survey-150, hover   IMU + GNSS + gimbal camera\n"
             "  room    hover                          IMU + RPLIDAR + D435i\n"
             "--duration cuts the flight short; --print-config prints the configuration it runs and exits.\n"
             "--images writes a survey flight's photos as geotagged JPEGs into DIR, as a camera would (GPS with\n"
             "the simulated receiver's standard error), and the true cameras into DIR/truth/cameras.csv, for\n"
             "strata survey --images DIR; --frames keeps only the first N photos.\n",
             out);
  return out == stdout ? 0 : 2;
}

// The sensors of each world, as a survey or roadway vehicle carries them.
std::string devices_yaml(const std::string& world) {
  if (world == "field") {
    return "  - {name: imu0, kind: bmi055}\n"
           "  - {name: gnss0, kind: gnss, rate_hz: 5, period_ms: 5}\n"
           "  - {name: cam0, kind: gimbal, width: 1920, height: 1200, fps: 2, pitch_deg: -90}\n";
  }
  return "  - {name: imu0, kind: bmi055}\n"
         "  - {name: lidar0, kind: rplidar, model: a2m8, mode: sensitivity}\n"
         "  - {name: depth0, kind: d435i, width: 848, height: 480, fps: 30}\n";
}

// Where there is sky, the estimator navigates on the IMU and GNSS (its pose goes into the log as
// /navigation/pose), in the frame the receiver's emulator is anchored to.
std::string navigation_yaml(const std::string& world) {
  if (world != "field") return "";
  return "navigation: {imu: imu0, gnss: gnss0, origin: {latitude_deg: 47.3977, longitude_deg: 8.5456, height_m: 488}}\n";
}

// --images: render and tag the survey's photos instead of flying the sensors.
int write_images(const std::string& world, const std::string& flight, const std::string& dir, std::uint64_t seed,
                 std::size_t frames) {
  auto scenario = apps::SimScenario::create(apps::ScenarioConfig{world, flight}, seed);
  if (!scenario.ok()) {
    std::fprintf(stderr, "strata sim: %s\n", scenario.error().message.c_str());
    return 2;
  }
  if (scenario.value()->survey_photos().empty()) {
    std::fprintf(stderr, "strata sim: --images needs a survey flight (field: survey-80, survey-100, survey-120, survey-150), not %s %s\n",
                 world.c_str(), scenario.value()->flight_name().c_str());
    return 2;
  }
  apps::SimSurveyImagesOptions options;
  options.out_dir = dir;
  options.seed = seed;
  options.max_frames = frames;
  const auto written = apps::write_sim_survey_images(*scenario.value(), options, stdout);
  if (!written.ok()) {
    std::fprintf(stderr, "strata sim: %s\n", written.error().message.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int cmd_sim(int argc, char** argv) {
  std::string world, flight, out, images, seed = "1";
  double duration_s = 0.0;
  std::size_t frames = 0;
  bool print_config = false;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "-h" || arg == "--help") return usage(stdout);
    if (arg == "--flight" && has_value) {
      flight = argv[++i];
    } else if (arg == "--out" && has_value) {
      out = argv[++i];
    } else if (arg == "--seed" && has_value) {
      seed = argv[++i];
      if (seed.empty() || seed.find_first_not_of("0123456789") != std::string::npos) {
        std::fprintf(stderr, "strata sim: --seed: expected a non-negative integer, got '%s'\n", seed.c_str());
        return 2;
      }
    } else if (arg == "--duration" && has_value) {
      char* end = nullptr;
      duration_s = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(duration_s > 0.0 && duration_s <= 1e6)) {
        std::fprintf(stderr, "strata sim: --duration: expected seconds > 0, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (arg == "--images" && has_value) {
      images = argv[++i];
    } else if (arg == "--frames" && has_value) {
      char* end = nullptr;
      const long long n = std::strtoll(argv[++i], &end, 10);
      if (*end != '\0' || n < 1 || n > 1000000) {
        std::fprintf(stderr, "strata sim: --frames: expected a count >= 1, got '%s'\n", argv[i]);
        return 2;
      }
      frames = static_cast<std::size_t>(n);
    } else if (arg == "--print-config") {
      print_config = true;
    } else if (arg.rfind("--", 0) != 0 && world.empty()) {
      world = arg;
    } else {
      std::fprintf(stderr, "strata sim: unexpected argument '%s'\n", arg.c_str());
      return usage(stderr);
    }
  }
  if (!images.empty()) {
    if (world.empty() || !out.empty() || print_config || duration_s > 0.0) {
      std::fprintf(stderr, "strata sim: --images goes with a world and --flight, --seed, --frames only\n");
      return usage(stderr);
    }
    return write_images(world, flight, images, std::strtoull(seed.c_str(), nullptr, 10), frames);
  }
  if (frames > 0) {
    std::fprintf(stderr, "strata sim: --frames goes with --images\n");
    return usage(stderr);
  }
  if (world.empty() || (out.empty() && !print_config)) return usage(stderr);
  if (apps::flights_of(world).empty()) {
    std::fprintf(stderr, "strata sim: unknown world '%s' (mine, field or room)\n", world.c_str());
    return 2;
  }
  const std::string log = out.empty() ? "sim.mcap" : out;
  const std::string yaml = "backend: sim\noutput_dir: " + log + ".out\nrun: {duration_s: " + std::to_string(duration_s) +
                           ", seed: " + seed + "}\nhealth: {period_ms: 1000, print: false}\nsim: {world: " + world +
                           (flight.empty() ? "" : ", flight: " + flight) + "}\nrecord: {path: " + log + "}\n" +
                           navigation_yaml(world) + "devices:\n" + devices_yaml(world);
  if (print_config) {
    std::fputs(yaml.c_str(), stdout);
    return 0;
  }
  auto config = apps::parse_config(yaml, "strata sim");
  if (!config.ok()) {
    std::fprintf(stderr, "strata sim: %s\n", config.error().message.c_str());
    return 2;
  }
  config.value().record.path = log;  // as given: relative to the working directory
  const std::optional<apps::RunSummary> run = run_with_progress(config.value(), "sim");
  if (!run) return 1;
  const apps::RunSummary& summary = *run;
  const apps::RecordSummary& r = summary.record;
  std::printf("simulated %.1f s of %s into %s: %llu messages, %llu bytes; %llu dropped, %llu write errors\n",
              summary.ran_for.to_seconds(), world.c_str(), log.c_str(), static_cast<unsigned long long>(r.messages),
              static_cast<unsigned long long>(r.bytes), static_cast<unsigned long long>(r.drops),
              static_cast<unsigned long long>(r.write_errors));
  return r.drops == 0 && r.write_errors == 0 && r.closed && summary.allocations_after_startup == 0 ? 0 : 1;
}

}  // namespace strata::cli

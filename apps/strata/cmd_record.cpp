#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "strata/apps/config.hpp"
#include "strata/apps/daemon.hpp"

namespace strata::cli {

namespace {

int usage(FILE* out) {
  std::fputs("usage: strata record CONFIG --out LOG [--duration S]\n"
             "Runs the daemon's job for CONFIG in this process and records every typed sample of every device\n"
             "into the MCAP log LOG (ROS 2 CDR channels, see docs/recording.md). The config's record: section,\n"
             "if any, gives the compression and chunk size; LOG replaces its path. --duration overrides\n"
             "run.duration_s (0: until SIGINT/SIGTERM). The log is closed properly on SIGINT and SIGTERM.\n",
             out);
  return out == stdout ? 0 : 2;
}
}  // namespace

int cmd_record(int argc, char** argv) {
  if (argc == 1 && std::strcmp(argv[0], "--help") == 0) return usage(stdout);
  const char* config_path = nullptr;
  const char* out = nullptr;
  const char* duration = nullptr;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out = argv[++i];
    } else if (std::strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
      duration = argv[++i];
    } else if (argv[i][0] != '-' && !config_path) {
      config_path = argv[i];
    } else {
      std::fprintf(stderr, "strata record: unexpected argument '%s'\n", argv[i]);
      return usage(stderr);
    }
  }
  if (!config_path || !out) return usage(stderr);
  auto config = apps::load_config(config_path);
  if (!config.ok()) {
    std::fprintf(stderr, "strata: %s\n", config.error().message.c_str());
    return 2;
  }
  apps::DaemonConfig& c = config.value();
  if (duration) {
    char* end = nullptr;
    const double seconds = std::strtod(duration, &end);
    if (end == duration || *end != '\0' || !(seconds >= 0.0) || seconds > 1e7) {
      std::fprintf(stderr, "strata record: --duration: expected seconds >= 0, got '%s'\n", duration);
      return 2;
    }
    c.run.duration = core::Duration::from_seconds(seconds);
  }
  c.record.path = out;  // as given: relative to the working directory, like every CLI path
  c.health.print = false;  // the progress bar owns the terminal

  const std::optional<apps::RunSummary> run = run_with_progress(c, "record");
  if (!run) return 1;
  const apps::RunSummary& summary = *run;
  const apps::RecordSummary& r = summary.record;
  std::printf("recorded %.1f s into %s: %llu messages in %llu chunks, %llu bytes; %llu dropped, %llu write errors\n",
              summary.ran_for.to_seconds(), r.path.c_str(), static_cast<unsigned long long>(r.messages),
              static_cast<unsigned long long>(r.chunks), static_cast<unsigned long long>(r.bytes),
              static_cast<unsigned long long>(r.drops), static_cast<unsigned long long>(r.write_errors));
  std::printf("%llu allocations after start-up; outputs: %s\n",
              static_cast<unsigned long long>(summary.allocations_after_startup),
              (c.output_dir / "summary.json").c_str());
  return summary.allocations_after_startup == 0 && r.write_errors == 0 && r.closed ? 0 : 1;
}

}  // namespace strata::cli

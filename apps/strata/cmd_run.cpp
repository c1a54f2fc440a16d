#include <cstdio>
#include <cstring>

#include "commands.hpp"
#include "strata/apps/config.hpp"
#include "strata/apps/daemon.hpp"

namespace strata::cli {

int cmd_run(int argc, char** argv) {
  if (argc != 1 || std::strcmp(argv[0], "--help") == 0) {
    std::fputs("usage: strata run CONFIG\nRuns what stratad would run for CONFIG, in this process, with a progress\n"
               "bar for simulated runs of fixed duration. Outputs go to the config's output_dir.\n",
               argc == 1 ? stdout : stderr);
    return argc == 1 ? 0 : 2;
  }
  auto config = apps::load_config(argv[0]);
  if (!config.ok()) {
    std::fprintf(stderr, "strata: %s\n", config.error().message.c_str());
    return 2;
  }
  config.value().health.print = false;  // the progress bar owns the terminal
  const std::optional<apps::RunSummary> run = run_with_progress(config.value(), "run");
  if (!run) return 1;
  const apps::RunSummary& summary = *run;
  std::printf("ran %.1f s, %llu health reports, %llu deadline misses, %llu allocations after start-up\n",
              summary.ran_for.to_seconds(), static_cast<unsigned long long>(summary.health_reports),
              static_cast<unsigned long long>(summary.deadline_misses),
              static_cast<unsigned long long>(summary.allocations_after_startup));
  std::printf("outputs: %s\n", (config.value().output_dir / "summary.json").c_str());
  return summary.allocations_after_startup == 0 ? 0 : 1;
}

}  // namespace strata::cli

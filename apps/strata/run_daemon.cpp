// The run the record, replay, run and sim commands share: the daemon for a configuration, in this
// process, under a progress bar, stopped cleanly by SIGINT or SIGTERM.
#include <signal.h>

#include <atomic>
#include <cstdio>

#include "commands.hpp"
#include "strata/apps/daemon.hpp"
#include "strata/apps/progress_bar.hpp"

namespace strata::cli {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true, std::memory_order_relaxed); }
}  // namespace

std::optional<apps::RunSummary> run_with_progress(const apps::DaemonConfig& config, const char* command) {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  auto daemon = apps::Daemon::create(config);
  if (!daemon.ok()) {
    std::fprintf(stderr, "strata %s: %s\n", command, daemon.error().message.c_str());
    return std::nullopt;
  }
  apps::RunSummary summary;
  {
    apps::ProgressBar bar(command);  // drawn only on a terminal; finished when it goes out of scope
    auto result = daemon.value()->run(g_stop, [&bar](double f) { bar.update(f); });
    if (!result.ok()) {
      std::fprintf(stderr, "strata %s: %s\n", command, result.error().message.c_str());
      return std::nullopt;
    }
    summary = result.value();
  }
  for (const std::string& w : summary.warnings) std::fprintf(stderr, "strata %s: warning: %s\n", command, w.c_str());
  return summary;
}

}  // namespace strata::cli

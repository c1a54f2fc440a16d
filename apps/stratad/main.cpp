// stratad: the onboard mapping daemon. `stratad --config FILE`.
// Exit codes: 0 after a clean stop, 2 for a bad command line or configuration, 1 for a failure while
// starting or running (the message says which device or file).
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <string>

#include "strata/apps/config.hpp"
#include "strata/apps/daemon.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) { g_stop.store(true, std::memory_order_relaxed); }

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int usage(FILE* out) {
  std::fputs(
      "usage: stratad --config FILE\n"
      "Runs the Strata mapping daemon with the devices and backend the configuration names.\n"
      "Stops cleanly on SIGINT or SIGTERM, or after run.duration_s. See docs/configuration.md.\n",
      out);
  return out == stdout ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--config") == 0 && i + 1 < argc) {
      config_path = argv[++i];
    } else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      return usage(stdout);
    } else {
      std::fprintf(stderr, "stratad: unexpected argument '%s'\n", argv[i]);
      return usage(stderr);
    }
  }
  if (config_path.empty()) return usage(stderr);

  auto config = strata::apps::load_config(config_path);
  if (!config.ok()) {
    std::fprintf(stderr, "stratad: %s\n", config.error().message.c_str());
    return 2;
  }
  install_signal_handlers();
  auto daemon = strata::apps::Daemon::create(config.value());
  if (!daemon.ok()) {
    std::fprintf(stderr, "stratad: %s\n", daemon.error().message.c_str());
    return daemon.error().code == strata::core::ErrorCode::config_error ? 2 : 1;
  }
  std::fprintf(stderr, "stratad: started (%s backend), writing to %s\n",
               strata::apps::to_string(config.value().backend),
               config.value().output_dir.c_str());
  const auto summary = daemon.value()->run(g_stop);
  if (!summary.ok()) {
    std::fprintf(stderr, "stratad: %s\n", summary.error().message.c_str());
    return 1;
  }
  for (const std::string& w : summary.value().warnings) std::fprintf(stderr, "stratad: warning: %s\n", w.c_str());
  std::fprintf(stderr, "stratad: stopped after %.1f s; %llu allocations after start-up; %llu deadline misses\n",
               summary.value().ran_for.to_seconds(),
               static_cast<unsigned long long>(summary.value().allocations_after_startup),
               static_cast<unsigned long long>(summary.value().deadline_misses));
  return 0;
}

// strata replay LOG [--speed X | --as-fast-as-possible] [--out DIR] [--record LOG2] [--duration S]:
// runs the recorded devices' real drivers again on simulated time, answered from LOG's device
// channels (the replay backend, docs/recording.md). The devices and their settings come from the
// log itself. --record writes what the drivers publish in replay into LOG2, to compare with the
// original's decoded channels.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "strata/apps/config.hpp"
#include "strata/apps/daemon.hpp"
#include "strata/apps/replay_session.hpp"

namespace strata::cli {

namespace {

int usage(FILE* out) {
  std::fputs("usage: strata replay LOG [--speed X | --as-fast-as-possible] [--out DIR] [--record LOG2] [--duration S]\n"
             "Runs the drivers of the devices recorded in LOG again, on simulated time, answered from its\n"
             "device channels (/<device>/io/<interface>). Default --as-fast-as-possible; --speed X paces the\n"
             "replay to X times the wall clock. Outputs (health.jsonl, summary.json) go to DIR (default\n"
             "out/replay); --record writes what the drivers publish into LOG2. --duration stops early.\n",
             out);
  return out == stdout ? 0 : 2;
}

}  // namespace

int cmd_replay(int argc, char** argv) {
  if (argc == 1 && std::strcmp(argv[0], "--help") == 0) return usage(stdout);
  const char* log = nullptr;
  const char* out_dir = "out/replay";
  const char* record = nullptr;
  double speed = 0.0;  // 0: as fast as possible
  double duration_s = 0.0;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--speed" && has_value) {
      char* end = nullptr;
      speed = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(speed >= 0.01 && speed <= 1000.0)) {
        std::fprintf(stderr, "strata replay: --speed: expected 0.01..1000, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (arg == "--as-fast-as-possible") {
      speed = 0.0;
    } else if (arg == "--out" && has_value) {
      out_dir = argv[++i];
    } else if (arg == "--record" && has_value) {
      record = argv[++i];
    } else if (arg == "--duration" && has_value) {
      char* end = nullptr;
      duration_s = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(duration_s >= 0.0 && duration_s <= 1e7)) {
        std::fprintf(stderr, "strata replay: --duration: expected seconds >= 0, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (arg[0] != '-' && log == nullptr) {
      log = argv[i];
    } else {
      std::fprintf(stderr, "strata replay: unexpected argument '%s'\n", argv[i]);
      return usage(stderr);
    }
  }
  if (log == nullptr) return usage(stderr);
  auto devices = apps::recorded_devices(log);
  if (!devices.ok()) {
    std::fprintf(stderr, "strata replay: %s\n", devices.error().message.c_str());
    return 1;
  }
  apps::DaemonConfig c;
  c.source = log;
  c.backend = apps::Backend::replay;
  c.output_dir = out_dir;
  c.replay.log = log;
  c.run.duration = core::Duration::from_seconds(duration_s);
  c.run.pace = speed > 0.0 ? apps::Pace::realtime : apps::Pace::fast;
  c.run.speed = speed > 0.0 ? speed : 1.0;
  c.health.print = false;  // the progress bar owns the terminal
  if (record != nullptr) {
    c.record.path = record;
    c.record.device_io = false;  // the replay's own answers would only repeat the log's
  }
  c.devices = std::move(devices).value();

  const std::optional<apps::RunSummary> run = run_with_progress(c, "replay");
  if (!run) return 1;
  const apps::RunSummary& summary = *run;
  const apps::ReplaySummary& r = summary.replay;
  std::printf("replayed %.1f s of %s through %zu devices: %llu data events, %llu transactions, %llu divergences, "
              "%llu calls past the log's end, %llu undecodable, %llu refused\n",
              summary.ran_for.to_seconds(), log, c.devices.size(), static_cast<unsigned long long>(r.data_events),
              static_cast<unsigned long long>(r.transactions), static_cast<unsigned long long>(r.divergences),
              static_cast<unsigned long long>(r.log_exhausted), static_cast<unsigned long long>(r.undecodable),
              static_cast<unsigned long long>(r.refused));
  if (record != nullptr) {
    std::printf("recorded %llu messages into %s\n", static_cast<unsigned long long>(summary.record.messages), record);
  }
  std::printf("outputs: %s\n", (c.output_dir / "summary.json").c_str());
  return r.divergences == 0 && r.undecodable == 0 && r.refused == 0 ? 0 : 1;
}

}  // namespace strata::cli

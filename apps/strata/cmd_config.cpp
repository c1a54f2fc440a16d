#include <cstdio>
#include <cstring>

#include "commands.hpp"
#include "strata/apps/config.hpp"

namespace strata::cli {

int cmd_config(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[0], "check") != 0) {
    std::fputs("usage: strata config check FILE\nChecks a stratad configuration and prints what it configures.\n",
               argc >= 1 && std::strcmp(argv[0], "--help") == 0 ? stdout : stderr);
    return argc >= 1 && std::strcmp(argv[0], "--help") == 0 ? 0 : 2;
  }
  const auto config = apps::load_config(argv[1]);
  if (!config.ok()) {
    std::fprintf(stderr, "strata: %s\n", config.error().message.c_str());
    return 2;
  }
  const apps::DaemonConfig& c = config.value();
  std::printf("%s: ok\n  backend: %s\n  output_dir: %s\n  duration: %s\n", argv[1],
              apps::to_string(c.backend), c.output_dir.c_str(),
              c.run.duration.ns == 0 ? "until stopped" : (std::to_string(c.run.duration.to_seconds()) + " s").c_str());
  for (const apps::DeviceConfig& d : c.devices) std::printf("  device %s (%s)\n", d.name.c_str(), d.kind.c_str());
  return 0;
}

}  // namespace strata::cli

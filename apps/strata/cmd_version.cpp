#include <cstdio>

#include "commands.hpp"
#include "strata/apps/device_runtime.hpp"
#include "strata/apps/version.hpp"

namespace strata::cli {

int cmd_version(int, char**) {
  std::printf("strata %s (%s, %s)\n", apps::kVersion, apps::kBuildType, apps::kTargetArch);
  std::printf("device kinds:");
  if (apps::device_kinds().empty()) std::printf(" none");
  for (const apps::DeviceKind& k : apps::device_kinds()) std::printf(" %.*s", static_cast<int>(k.kind.size()), k.kind.data());
  std::printf("\n");
  return 0;
}

}  // namespace strata::cli

#pragma once
// output_dir/summary.json: what a run did, per task and per device, written once at shutdown
// (to a temporary file, then renamed, so a reader never sees half a summary).
#include <memory>
#include <span>

#include "strata/apps/config.hpp"
#include "strata/apps/daemon.hpp"
#include "strata/apps/device_runtime.hpp"
#include "strata/rtos_sim/executive.hpp"

namespace strata::apps {

core::InitStatus write_run_summary(const DaemonConfig& config, const rtos_sim::Executive& executive,
                                   std::span<const std::unique_ptr<DeviceRuntime>> devices, const RunSummary& summary);

// JSON string literal with escapes.
std::string json_quote(std::string_view text);

}  // namespace strata::apps

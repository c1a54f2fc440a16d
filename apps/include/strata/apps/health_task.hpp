#pragma once
// The daemon's periodic health report: per device its sample rate, drops, errors and link state; per
// task its CPU load, deadline misses and worst response; and the heap allocations since start-up.
// One human line on stdout and one JSON line in health.jsonl per report; it also feeds the systemd
// watchdog. Runs on the real-time path: fixed buffers, write(2), nothing allocated.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "strata/apps/device_runtime.hpp"
#include "strata/apps/sd_notify.hpp"
#include "strata/apps/text_buffer.hpp"
#include "strata/core/task.hpp"
#include "strata/rtos_sim/executive.hpp"

namespace strata::apps {

class HealthTask final : public core::Task {
 public:
  static constexpr std::size_t kMaxReportedTasks = 64;  // SimExecutive's task capacity

  // health_fd: an open file for health.jsonl; print_fd: -1 for none (e.g. STDOUT_FILENO).
  // task_period: how often the executive runs this task (at most half the watchdog interval);
  // a report is written every report_period, counted in runs so thread wake-up jitter cannot skip one.
  HealthTask(const rtos_sim::Executive& executive, std::span<const std::unique_ptr<DeviceRuntime>> devices,
             SystemdNotifier& notifier, int health_fd, int print_fd, core::Duration task_period,
             core::Duration report_period);

  std::string_view name() const override { return "health"; }
  void step(core::Timestamp now) override;
  std::uint64_t reports() const { return reports_; }
  std::uint64_t write_failures() const { return write_failures_; }

 private:
  void report(core::Timestamp now);
  void write_all(int fd, std::string_view text);

  const rtos_sim::Executive& executive_;
  std::span<const std::unique_ptr<DeviceRuntime>> devices_;
  SystemdNotifier& notifier_;
  int health_fd_;
  int print_fd_;
  std::uint64_t runs_per_report_;
  std::uint64_t runs_ = 0;
  core::Timestamp last_report_{};
  std::vector<std::uint64_t> last_samples_;    // sized at construction
  std::vector<core::Duration> last_busy_;      // sized at construction
  TextBuffer<8192> line_;
  TextBuffer<16384> json_;
  std::uint64_t reports_ = 0;
  std::uint64_t write_failures_ = 0;
};

}  // namespace strata::apps

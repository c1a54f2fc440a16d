#pragma once
// Folds a task's scheduling events into a TaskStats. Both executives use it, so the figures mean the
// same in simulation and on threads. Not thread-safe: one writer (the executive or the task's thread).
#include <cstdint>

#include "strata/core/time.hpp"
#include "strata/rtos_sim/task_spec.hpp"

namespace strata::rtos_sim {

class StatsAccumulator {
 public:
  void on_release() { ++stats_.releases; }
  // A release instant that got no job of its own.
  void on_skipped_release() { on_skipped_releases(1); }
  void on_skipped_releases(std::uint64_t n) {
    stats_.releases += n;
    stats_.skipped_releases += n;
  }
  // latency: start - release.
  void on_start(core::Duration latency) {
    if (!started_any_ || latency < min_latency_) min_latency_ = latency;
    if (!started_any_ || latency > stats_.worst_start_latency) stats_.worst_start_latency = latency;
    started_any_ = true;
    stats_.start_jitter = stats_.worst_start_latency - min_latency_;
  }
  void on_executed(core::Duration ran) { stats_.busy += ran; }
  // response: completion - release.
  void on_complete(core::Duration response) {
    if (stats_.completions == 0 || response < stats_.best_response) stats_.best_response = response;
    if (stats_.completions == 0 || response > stats_.worst_response) stats_.worst_response = response;
    ++stats_.completions;
    stats_.total_response += response;
  }
  void on_deadline_miss() { ++stats_.deadline_misses; }
  void on_fault_skip() { ++stats_.fault_skips; }
  void on_overrun() { ++stats_.overruns; }

  const TaskStats& stats() const { return stats_; }

 private:
  TaskStats stats_{};
  core::Duration min_latency_{};
  bool started_any_ = false;
};

}  // namespace strata::rtos_sim

#pragma once
// What an application tells an executive about a task, and the statistics an executive keeps for it.
// Both executives (SimExecutive, ThreadExecutive) take the same TaskSpec and report the same TaskStats.
#include <cstdint>

#include "strata/core/status.hpp"
#include "strata/core/task.hpp"
#include "strata/core/time.hpp"

namespace strata::rtos_sim {

enum class TaskKind : std::uint8_t { periodic, event };

struct TaskSpec {
  core::Task* task = nullptr;
  TaskKind kind = TaskKind::periodic;
  core::Duration period{};       // periodic tasks: release every period
  core::Duration offset{};       // periodic tasks: first release this long after start
  core::Duration deadline{};     // relative; zero means = period. Event tasks must set it.
  int priority = 0;              // larger = more urgent (fixed priority)
  core::Duration cost{};         // SimExecutive: modelled execution time per job
  core::Duration cost_jitter{};  // SimExecutive: plus uniform [0, jitter) per job from the seeded RNG
  int cpu = -1;                  // ThreadExecutive: CPU affinity, -1 = any
};

// A plain snapshot. Every release instant counts in `releases`; those that did not get a job of their
// own (the task's previous job was still outstanding) also count in `skipped_releases`.
struct TaskStats {
  std::uint64_t releases = 0;
  std::uint64_t completions = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t skipped_releases = 0;
  std::uint64_t fault_skips = 0;     // SimExecutive: jobs a FaultHook dropped (a stalled task)
  std::uint64_t overruns = 0;        // SimExecutive: jobs a FaultHook gave extra execution time
  core::Duration worst_response{};   // completion - release
  core::Duration best_response{};    // zero until the first completion
  core::Duration total_response{};   // sum over completions, for the mean
  core::Duration busy{};             // total execution time
  core::Duration start_jitter{};     // max - min of (start - release)
  core::Duration worst_start_latency{};  // max of (start - release)

  bool operator==(const TaskStats&) const = default;

  core::Duration mean_response() const {
    return completions == 0 ? core::Duration{}
                            : core::Duration{total_response.ns / static_cast<std::int64_t>(completions)};
  }
  // Fraction of `window` this task kept the CPU busy (busy / window).
  double utilisation(core::Duration window) const {
    return window.ns <= 0 ? 0.0 : static_cast<double>(busy.ns) / static_cast<double>(window.ns);
  }
};

// The deadline a spec means: its own, or the period when left at zero.
inline core::Duration effective_deadline(const TaskSpec& spec) {
  return spec.deadline.ns == 0 ? spec.period : spec.deadline;
}

// Checks a spec before an executive accepts it. Periodic tasks need a period > 0 and a constrained
// deadline (0 < deadline <= period), because each task has at most one job outstanding.
core::InitStatus validate_spec(const TaskSpec& spec);

}  // namespace strata::rtos_sim

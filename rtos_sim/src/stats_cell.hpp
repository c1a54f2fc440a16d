#pragma once
// Publishes one thread's TaskStats so any other thread can read a consistent snapshot while it runs.
// Two buffers under a sequence counter: the writer fills the buffer readers are not being pointed at,
// so a reader that preempts the writer (a higher SCHED_FIFO priority on the same CPU) reads the other,
// finished buffer and never spins waiting for the writer. Every field is an atomic: clean under TSan.
// Ordering comes from release stores / acquire loads on the fields themselves rather than standalone
// fences, which ThreadSanitizer does not model: a reader that sees any field of a newer write also
// sees the counter that announced it.
#include <atomic>
#include <cstdint>

#include "strata/rtos_sim/task_spec.hpp"

namespace strata::rtos_sim::detail {

class StatsCell {
 public:
  // One writer only.
  void publish(const TaskStats& s) {
    const std::uint64_t seq = seq_.load(std::memory_order_relaxed);  // even: n writes done
    seq_.store(seq + 1, std::memory_order_relaxed);                  // odd: write n+1 in progress
    buffers_[(seq / 2 + 1) % 2].store(s);
    seq_.store(seq + 2, std::memory_order_release);
  }

  TaskStats read() const {
    for (;;) {
      const std::uint64_t seq = seq_.load(std::memory_order_acquire);
      const std::uint64_t done = seq / 2;  // writes finished; the latest is in buffers_[done % 2]
      const TaskStats s = buffers_[done % 2].load();
      // Write done+2 reuses that buffer; it starts by making the counter 2*done+3.
      if (seq_.load(std::memory_order_relaxed) < 2 * done + 3) return s;
    }
  }

 private:
  struct Buffer {
    std::atomic<std::uint64_t> counts[6]{};
    std::atomic<std::int64_t> durations[6]{};

    void store(const TaskStats& s) {
      const std::uint64_t c[6] = {s.releases, s.completions, s.deadline_misses,
                                  s.skipped_releases, s.fault_skips, s.overruns};
      const std::int64_t d[6] = {s.worst_response.ns, s.best_response.ns, s.total_response.ns,
                                 s.busy.ns, s.start_jitter.ns, s.worst_start_latency.ns};
      for (int i = 0; i < 6; ++i) counts[i].store(c[i], std::memory_order_release);
      for (int i = 0; i < 6; ++i) durations[i].store(d[i], std::memory_order_release);
    }
    TaskStats load() const {
      const auto c = [&](int i) { return counts[i].load(std::memory_order_acquire); };
      const auto d = [&](int i) { return core::Duration{durations[i].load(std::memory_order_acquire)}; };
      TaskStats s;
      s.releases = c(0);
      s.completions = c(1);
      s.deadline_misses = c(2);
      s.skipped_releases = c(3);
      s.fault_skips = c(4);
      s.overruns = c(5);
      s.worst_response = d(0);
      s.best_response = d(1);
      s.total_response = d(2);
      s.busy = d(3);
      s.start_jitter = d(4);
      s.worst_start_latency = d(5);
      return s;
    }
  };

  std::atomic<std::uint64_t> seq_{0};
  Buffer buffers_[2];
};

}  // namespace strata::rtos_sim::detail

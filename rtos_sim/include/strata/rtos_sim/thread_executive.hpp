#pragma once
// Runs the same Task objects on Linux threads: one thread per task.
//
// Periodic threads sleep with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) until start + offset +
// k*period (absolute, so no drift); a release that passes while the previous job still runs is skipped.
// Event threads block on a C++20 std::atomic wait over a wake generation counter; wakes that arrive
// before the job starts are coalesced into it and a wake during the job yields one follow-up job, as in
// SimExecutive. Response times are measured with the Clock passed in, which must read CLOCK_MONOTONIC
// (core::MonotonicClock), the clock the sleeps use. A job that never returns is never counted as a
// deadline miss here (misses are judged at completion).
//
// start() creates the threads, then asks for mlockall(MCL_CURRENT | MCL_FUTURE), SCHED_FIFO (TaskSpec
// priorities mapped in order onto sched_get_priority_min..max, see priority_map.hpp) and CPU affinity.
// Whatever the OS refuses (EPERM without CAP_SYS_NICE / CAP_IPC_LOCK, a CPU that does not exist)
// becomes a warning and the executive runs with what it has. TaskSpec cost fields are ignored here. request_stop() interrupts sleeping periodic threads with a signal (ThreadOptions::
// stop_signal, SIGRTMIN by default; a no-op handler is installed only if the signal has none).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "strata/core/clock.hpp"
#include "strata/rtos_sim/executive.hpp"

namespace strata::rtos_sim {

struct ThreadOptions {
  bool realtime = true;     // SCHED_FIFO when permitted
  bool lock_memory = true;  // mlockall when permitted; undone (munlockall) when the executive is destroyed
  int stop_signal = 0;      // signal that interrupts sleeping periodic threads on stop; 0 = SIGRTMIN
  // Per-thread stack; 0 = the system default (often 8 MiB, all of it locked by mlockall).
  std::size_t stack_bytes = 0;
};

class ThreadExecutive final : public Executive {
 public:
  ThreadExecutive(const core::Clock& clock, ThreadOptions options = {});
  ThreadExecutive(const ThreadExecutive&) = delete;
  ThreadExecutive& operator=(const ThreadExecutive&) = delete;
  // Stops and joins the threads if that has not been done.
  ~ThreadExecutive() override;

  core::InitResult<core::TaskId> add_task(const TaskSpec& spec) override;
  // Consistent snapshot, readable from any thread while the tasks run.
  TaskStats stats(core::TaskId task) const override;
  std::size_t task_count() const override { return workers_.size(); }
  std::string_view task_name(core::TaskId task) const override;
  core::Duration elapsed() const override;

  // Creates the threads, applies scheduling, then releases them together (time zero for the offsets).
  // Fails only if a thread cannot be created (then no thread is left running) or on a second call.
  core::InitStatus start();
  // What start() could not have: each entry is a full sentence. Stable once start() has returned.
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Asks every thread to finish after its current job. Non-blocking; callable from any thread (also a
  // task) once start() has returned, or before it.
  void request_stop();
  bool stop_requested() const { return stop_.load(std::memory_order_acquire); }
  // Waits for every thread to exit; call after request_stop().
  void join();
  // Lock-free and non-blocking: callable from any thread, e.g. a driver's reader. Ignored for periodic
  // tasks and unknown ids.
  void wake(core::TaskId task) override;

 private:
  struct Worker;

  static void* thread_main(void* worker);
  void run_periodic(Worker& w);
  void run_event(Worker& w);
  core::Timestamp run_job(Worker& w, core::Timestamp release);
  bool sleep_until(core::Timestamp t) const;
  void apply_scheduling();
  void install_stop_signal();
  void warn(std::string text) { warnings_.push_back(std::move(text)); }

  const core::Clock& clock_;
  ThreadOptions options_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::vector<std::string> warnings_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint32_t> gate_{0};  // 1 once start() has configured every thread
  std::atomic<std::int64_t> start_ns_{0};
  int stop_signal_ = 0;
  bool started_ = false;
  bool joined_ = false;
  bool memory_locked_ = false;
};

}  // namespace strata::rtos_sim

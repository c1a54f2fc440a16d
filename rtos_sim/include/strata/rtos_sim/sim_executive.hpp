#pragma once
// A deterministic discrete-event simulation of ONE CPU under fixed-priority preemptive scheduling.
//
// Time is virtual (ns) and owned by the executive: it moves the SimulatedClock to each instant it
// processes, and nothing else may advance that clock while tasks run. A job is ready from its release;
// the highest-priority ready job holds the CPU (equal priorities: earlier release, then lower TaskId;
// equal priorities do not preempt each other). When a job is first dispatched the executive calls
// task->step(now) at that dispatch time: the task's code runs, in zero virtual time, at the START of its
// job. The job then holds the CPU for its modelled cost (cost + [0, cost_jitter) from the seeded RNG +
// any FaultHook extra cost) and can be preempted and resumed; it completes when the cost is used up.
//
// Per task at most one job is outstanding. A periodic release that finds the previous job outstanding
// is skipped (counted, not queued). Event tasks coalesce instead, so a wake is never lost: a wake while
// the job has not started yet is redundant (skipped, the job will see it); a wake after the job's step()
// has run becomes one follow-up job, released at the wake time and ready when the current job ends;
// further wakes before that are skipped. ThreadExecutive behaves the same way.
//
// A deadline miss is recorded at the absolute deadline if the job has not completed by then (a job
// completing exactly at its deadline is on time); the job still runs to completion.
//
// At one instant the executive handles, in order: the running job's completion, deadline misses (in
// TaskId order), releases (by priority, then queue order), then dispatch. Same seed and same inputs give
// the same trace, bit for bit. After construction and add_task nothing on the run path allocates.
//
// Single-threaded: call everything (wake() included) from the thread that calls run_until, or from the
// tasks' step(). Not re-entrant: a step() must not call run_until. A zero-cost event task that wakes
// itself from step() would loop at one instant; give such a task a cost.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "strata/core/clock.hpp"
#include "strata/core/random.hpp"
#include "strata/core/static_vector.hpp"
#include "strata/rtos_sim/event_queue.hpp"
#include "strata/rtos_sim/executive.hpp"
#include "strata/rtos_sim/fault_hook.hpp"
#include "strata/rtos_sim/stats_accumulator.hpp"
#include "strata/rtos_sim/trace.hpp"

namespace strata::rtos_sim {

class SimExecutive final : public Executive {
 public:
  static constexpr std::size_t kMaxTasks = 64;
  // Pending releases: one per periodic task plus queued wakes (wake_at in the future).
  static constexpr std::size_t kMaxEvents = 1024;
  static_assert(kMaxEvents > kMaxTasks, "periodic releases must always fit in the queue");

  SimExecutive(core::SimulatedClock& clock, std::uint64_t seed,
               std::size_t trace_capacity = TraceLog::kDefaultCapacity);
  SimExecutive(const SimExecutive&) = delete;
  SimExecutive& operator=(const SimExecutive&) = delete;

  core::InitResult<core::TaskId> add_task(const TaskSpec& spec) override;
  TaskStats stats(core::TaskId task) const override;
  std::size_t task_count() const override { return tasks_.size(); }
  std::string_view task_name(core::TaskId task) const override;
  core::Duration elapsed() const override { return started_ ? now_ - start_ : core::Duration{}; }

  // Not owned; nullptr removes it.
  void set_fault_hook(FaultHook* hook) { hook_ = hook; }

  // Starts on the first call (periodic task k's first release is then at now + offset). Processes every
  // instant <= end, then advances the clock to end.
  void run_until(core::Timestamp end);
  void run_for(core::Duration span) { run_until(now_ + span); }

  // Releases an event task at the current time (from a task's step(): at that task's start time).
  // Ignored for periodic tasks and unknown ids.
  void wake(core::TaskId task) override;
  // Releases an event task at t (the current time if t is in the past). False for periodic tasks,
  // unknown ids, or when the release queue is full (counted in dropped_wakes()).
  bool wake_at(core::TaskId task, core::Timestamp t);

  std::uint64_t trace_hash() const { return trace_.hash(); }
  const TraceLog& trace() const { return trace_; }
  core::Rng& rng() { return rng_; }
  core::Timestamp now() const { return now_; }
  std::uint64_t dropped_wakes() const { return dropped_wakes_; }
  // The task holding the CPU, if any.
  std::optional<core::TaskId> running() const { return running_; }

 private:
  struct Job {
    std::uint64_t index = 0;  // release index k (k-th period or k-th wake)
    core::Timestamp release{};
    core::Timestamp deadline{};
    core::Duration remaining{};
    bool started = false;
    bool missed = false;
  };
  struct SimTask {
    TaskSpec spec;
    core::Duration deadline{};
    std::uint64_t next_index = 0;   // event tasks: index of the next wake
    std::optional<Job> job;         // the outstanding job
    std::optional<Job> follow_up;   // event tasks: the coalesced wake waiting for `job` to end
    StatsAccumulator stats;
  };

  void start();
  std::optional<core::Timestamp> next_instant() const;
  void advance_to(core::Timestamp t);
  void complete_running();
  void end_job(core::TaskId id);
  void check_deadlines();
  void handle_release(const SimEvent& e);
  void release_periodic(core::TaskId id, std::uint64_t index);
  void release_event(core::TaskId id, core::Timestamp release);
  void dispatch();
  std::optional<core::TaskId> pick_ready() const;
  bool first_dispatch(core::TaskId id);
  Job make_job(const SimTask& t, std::uint64_t index, core::Timestamp release) const;
  void trace(TraceKind kind, core::TaskId id, std::uint64_t job);

  core::SimulatedClock& clock_;
  core::Rng rng_;
  FaultHook* hook_ = nullptr;
  core::StaticVector<SimTask, kMaxTasks> tasks_;
  EventQueue<kMaxEvents> queue_;
  std::size_t queued_wakes_ = 0;  // wake events in queue_; the rest of it is one release per periodic task
  TraceLog trace_;
  core::Timestamp now_{};
  core::Timestamp start_{};
  std::optional<core::TaskId> running_;
  std::uint64_t dropped_wakes_ = 0;
  bool started_ = false;
};

}  // namespace strata::rtos_sim

#include "strata/rtos_sim/sim_executive.hpp"

#include <algorithm>
#include <string>

namespace strata::rtos_sim {

using core::Duration;
using core::TaskId;
using core::Timestamp;

SimExecutive::SimExecutive(core::SimulatedClock& clock, std::uint64_t seed, std::size_t trace_capacity)
    : clock_(clock), rng_(seed), trace_(trace_capacity), now_(clock.now()) {}

core::InitResult<TaskId> SimExecutive::add_task(const TaskSpec& spec) {
  if (started_) {
    return core::InitError{core::ErrorCode::config_error,
                           "rtos_sim: add_task after the simulation started (tasks are added at start-up)"};
  }
  if (auto valid = validate_spec(spec); !valid) return valid.error();
  if (tasks_.full()) {
    return core::InitError{core::ErrorCode::capacity_exceeded,
                           "rtos_sim: more than " + std::to_string(kMaxTasks) + " tasks"};
  }
  SimTask* t = tasks_.emplace_back();
  t->spec = spec;
  t->deadline = effective_deadline(spec);
  return static_cast<TaskId>(tasks_.size() - 1);
}

TaskStats SimExecutive::stats(TaskId task) const {
  return task < tasks_.size() ? tasks_[task].stats.stats() : TaskStats{};
}

std::string_view SimExecutive::task_name(TaskId task) const {
  return task < tasks_.size() ? tasks_[task].spec.task->name() : std::string_view{};
}

void SimExecutive::start() {
  started_ = true;
  start_ = now_;
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    const TaskSpec& spec = tasks_[i].spec;
    if (spec.kind != TaskKind::periodic) continue;
    // Fits: queued wakes are capped at kMaxEvents - kMaxTasks.
    [[maybe_unused]] const bool queued =
        queue_.push(SimEvent{start_ + spec.offset, spec.priority, 0, static_cast<TaskId>(i), 0});
  }
}

void SimExecutive::run_until(Timestamp end) {
  if (!started_) start();
  while (const std::optional<Timestamp> t = next_instant()) {
    if (*t > end) break;
    advance_to(*t);
    if (running_ && tasks_[*running_].job->remaining.ns == 0) complete_running();
    check_deadlines();
    while (!queue_.empty() && queue_.top().time <= now_) handle_release(queue_.pop());
    dispatch();
  }
  advance_to(end);
}

void SimExecutive::wake(TaskId task) { wake_at(task, now_); }

bool SimExecutive::wake_at(TaskId task, Timestamp t) {
  if (task >= tasks_.size() || tasks_[task].spec.kind != TaskKind::event) return false;
  if (queued_wakes_ >= kMaxEvents - kMaxTasks) {
    ++dropped_wakes_;
    return false;
  }
  [[maybe_unused]] const bool queued =
      queue_.push(SimEvent{std::max(t, now_), tasks_[task].spec.priority, 0, task, 0});
  ++queued_wakes_;
  return true;
}

// The earliest of: the running job's completion, an outstanding job's deadline, a queued release.
// Never earlier than now (a follow-up job may inherit a deadline that has already passed).
std::optional<Timestamp> SimExecutive::next_instant() const {
  std::optional<Timestamp> next;
  const auto consider = [&](Timestamp t) {
    t = std::max(t, now_);
    if (!next || t < *next) next = t;
  };
  if (running_) consider(now_ + tasks_[*running_].job->remaining);
  if (!queue_.empty()) consider(queue_.top().time);
  for (const SimTask& t : tasks_) {
    if (t.job && !t.job->missed) consider(t.job->deadline);
    if (t.follow_up && !t.follow_up->missed) consider(t.follow_up->deadline);
  }
  return next;
}

// Charges the running job for the CPU time up to t. next_instant() never passes its completion.
void SimExecutive::advance_to(Timestamp t) {
  if (t <= now_) return;
  if (running_) {
    const Duration ran = t - now_;
    SimTask& task = tasks_[*running_];
    task.job->remaining -= ran;
    task.stats.on_executed(ran);
  }
  now_ = t;
  clock_.advance_to(t);
}

void SimExecutive::complete_running() {
  const TaskId id = *running_;
  SimTask& t = tasks_[id];
  trace(TraceKind::complete, id, t.job->index);
  t.stats.on_complete(now_ - t.job->release);
  running_.reset();
  end_job(id);
}

void SimExecutive::end_job(TaskId id) {
  SimTask& t = tasks_[id];
  t.job = t.follow_up;
  t.follow_up.reset();
}

void SimExecutive::check_deadlines() {
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    for (std::optional<Job>* slot : {&tasks_[i].job, &tasks_[i].follow_up}) {
      Job* j = slot->has_value() ? &**slot : nullptr;
      if (j == nullptr || j->missed || j->deadline > now_) continue;
      j->missed = true;
      tasks_[i].stats.on_deadline_miss();
      trace(TraceKind::deadline_miss, static_cast<TaskId>(i), j->index);
    }
  }
}

void SimExecutive::handle_release(const SimEvent& e) {
  const TaskSpec& spec = tasks_[e.task].spec;
  if (spec.kind == TaskKind::periodic) {
    // Release k+1 from the start time, not from this release: no drift.
    const std::uint64_t next = e.job + 1;
    [[maybe_unused]] const bool queued = queue_.push(SimEvent{
        start_ + spec.offset + spec.period * static_cast<std::int64_t>(next), spec.priority, 0, e.task, next});
    release_periodic(e.task, e.job);
  } else {
    --queued_wakes_;
    release_event(e.task, e.time);
  }
}

void SimExecutive::release_periodic(TaskId id, std::uint64_t index) {
  SimTask& t = tasks_[id];
  if (t.job) {
    trace(TraceKind::skip, id, index);
    t.stats.on_skipped_release();
    return;
  }
  t.job = make_job(t, index, now_);
  trace(TraceKind::release, id, index);
  t.stats.on_release();
}

void SimExecutive::release_event(TaskId id, Timestamp release) {
  SimTask& t = tasks_[id];
  const std::uint64_t index = t.next_index++;
  if (!t.job) {
    t.job = make_job(t, index, release);
  } else if (t.job->started && !t.follow_up) {
    // The job's step() already ran and cannot have seen what this wake signals.
    t.follow_up = make_job(t, index, release);
  } else {
    trace(TraceKind::skip, id, index);
    t.stats.on_skipped_release();
    return;
  }
  trace(TraceKind::release, id, index);
  t.stats.on_release();
}

SimExecutive::Job SimExecutive::make_job(const SimTask& t, std::uint64_t index, Timestamp release) const {
  Job j;
  j.index = index;
  j.release = release;
  j.deadline = release + t.deadline;
  return j;
}

std::optional<TaskId> SimExecutive::pick_ready() const {
  std::optional<TaskId> best;
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    const SimTask& t = tasks_[i];
    if (!t.job) continue;
    if (best) {
      const SimTask& b = tasks_[*best];
      if (t.spec.priority < b.spec.priority) continue;
      if (t.spec.priority == b.spec.priority && t.job->release >= b.job->release) continue;
    }
    best = static_cast<TaskId>(i);
  }
  return best;
}

void SimExecutive::dispatch() {
  for (;;) {
    const std::optional<TaskId> best = pick_ready();
    if (!best) return;
    if (running_) {
      if (*best == *running_) return;
      // Equal priorities run to completion in release order.
      if (tasks_[*best].spec.priority <= tasks_[*running_].spec.priority) return;
      trace(TraceKind::preempt, *running_, tasks_[*running_].job->index);
      running_.reset();
    }
    Job& j = *tasks_[*best].job;
    if (j.started) {
      trace(TraceKind::resume, *best, j.index);
      running_ = best;
      return;
    }
    if (first_dispatch(*best)) return;
    // The fault hook dropped that job: pick again.
  }
}

// Draws the job's cost, consults the fault hook, then runs the task's code at this instant.
// Returns false when the hook dropped the job.
bool SimExecutive::first_dispatch(TaskId id) {
  SimTask& t = tasks_[id];
  Job& j = *t.job;
  Duration cost = t.spec.cost;
  if (t.spec.cost_jitter.ns > 0) {
    cost += Duration{static_cast<std::int64_t>(rng_.below(static_cast<std::uint64_t>(t.spec.cost_jitter.ns)))};
  }
  if (hook_ != nullptr) {
    const FaultHook::Decision d = hook_->before_job(id, j.release, rng_);
    if (d.skip) {
      trace(TraceKind::fault_skip, id, j.index);
      t.stats.on_fault_skip();
      end_job(id);
      return false;
    }
    if (d.extra_cost.ns > 0) {
      cost += d.extra_cost;
      t.stats.on_overrun();
    }
  }
  j.remaining = cost;
  j.started = true;
  trace(TraceKind::start, id, j.index);
  t.stats.on_start(now_ - j.release);
  running_ = id;
  clock_.advance_to(now_);
  t.spec.task->step(now_);
  return true;
}

void SimExecutive::trace(TraceKind kind, TaskId id, std::uint64_t job) {
  trace_.record(TraceRecord{now_, kind, id, job});
}

}  // namespace strata::rtos_sim

#include "strata/rtos_sim/thread_executive.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <limits>

#include "stats_cell.hpp"
#include "strata/rtos_sim/priority_map.hpp"
#include "strata/rtos_sim/stats_accumulator.hpp"

namespace strata::rtos_sim {

using core::Duration;
using core::TaskId;
using core::Timestamp;

namespace {

constexpr std::int64_t kNoRelease = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kNsPerSecond = 1000000000;

timespec to_timespec(Timestamp t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t.ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(t.ns % kNsPerSecond);
  return ts;
}

// Its only job is to exist: a caught signal makes clock_nanosleep return EINTR.
void on_stop_signal(int) {}

std::string errno_text(int err) {
  char buf[128];
  return std::string(strerror_r(err, buf, sizeof buf)) + " (errno " + std::to_string(err) + ")";
}

}  // namespace

struct ThreadExecutive::Worker {
  ThreadExecutive* owner = nullptr;
  TaskSpec spec;
  Duration deadline{};
  pthread_t thread{};
  bool created = false;
  std::atomic<bool> exited{false};
  // Event tasks: bumped by every wake(); the thread waits for it to change.
  std::atomic<std::uint32_t> wakes{0};
  // Event tasks: time of the oldest wake not yet taken by a job, or kNoRelease.
  std::atomic<std::int64_t> pending_release_ns{kNoRelease};
  StatsAccumulator stats;  // touched by this worker's thread only
  detail::StatsCell published;
};

ThreadExecutive::ThreadExecutive(const core::Clock& clock, ThreadOptions options)
    : clock_(clock), options_(options) {}

ThreadExecutive::~ThreadExecutive() {
  request_stop();
  join();
  if (memory_locked_) munlockall();
}

core::InitResult<TaskId> ThreadExecutive::add_task(const TaskSpec& spec) {
  if (started_) {
    return core::InitError{core::ErrorCode::config_error,
                           "rtos_sim: add_task after ThreadExecutive::start (tasks are added at start-up)"};
  }
  if (auto valid = validate_spec(spec); !valid) return valid.error();
  if (spec.cpu >= CPU_SETSIZE) {
    return core::InitError{core::ErrorCode::config_error, "rtos_sim task '" + std::string(spec.task->name()) +
                                                              "': cpu " + std::to_string(spec.cpu) +
                                                              " is beyond CPU_SETSIZE"};
  }
  if (workers_.size() > std::numeric_limits<TaskId>::max()) {
    return core::InitError{core::ErrorCode::capacity_exceeded, "rtos_sim: too many tasks"};
  }
  auto w = std::make_unique<Worker>();
  w->owner = this;
  w->spec = spec;
  w->deadline = effective_deadline(spec);
  workers_.push_back(std::move(w));
  return static_cast<TaskId>(workers_.size() - 1);
}

TaskStats ThreadExecutive::stats(TaskId task) const {
  return task < workers_.size() ? workers_[task]->published.read() : TaskStats{};
}

std::string_view ThreadExecutive::task_name(TaskId task) const {
  return task < workers_.size() ? workers_[task]->spec.task->name() : std::string_view{};
}

core::Duration ThreadExecutive::elapsed() const {
  const std::int64_t start = start_ns_.load(std::memory_order_acquire);
  return start == 0 ? Duration{} : clock_.now() - Timestamp{start};
}

core::InitStatus ThreadExecutive::start() {
  if (started_) return core::InitError{core::ErrorCode::config_error, "rtos_sim: ThreadExecutive started twice"};
  started_ = true;

  install_stop_signal();

  pthread_attr_t attr;
  pthread_attr_init(&attr);
  if (options_.stack_bytes != 0) {
    const int rc = pthread_attr_setstacksize(&attr, options_.stack_bytes);
    if (rc != 0) warn("rtos_sim: stack size " + std::to_string(options_.stack_bytes) + " refused: " + errno_text(rc));
  }
  for (auto& w : workers_) {
    const int rc = pthread_create(&w->thread, &attr, &ThreadExecutive::thread_main, w.get());
    if (rc != 0) {
      pthread_attr_destroy(&attr);
      const std::string name(w->spec.task->name());
      request_stop();
      join();
      return core::os_error("rtos_sim task '" + name + "'", "pthread_create", rc);
    }
    w->created = true;
    // Best effort: the kernel's limit is 15 characters.
    const std::string thread_name(w->spec.task->name().substr(0, 15));
    pthread_setname_np(w->thread, thread_name.c_str());
  }
  pthread_attr_destroy(&attr);

  // After the threads exist: their stacks get locked too, and MCL_FUTURE cannot make a stack mapping
  // fail against RLIMIT_MEMLOCK halfway through creating them.
  if (options_.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      memory_locked_ = true;
    } else {
      warn("rtos_sim: mlockall failed: " + errno_text(errno) + "; memory stays pageable");
    }
  }
  apply_scheduling();

  // Clamp away from 0, which elapsed() reads as "not started".
  const Timestamp now = clock_.now();
  start_ns_.store(now.ns == 0 ? 1 : now.ns, std::memory_order_release);
  gate_.store(1, std::memory_order_release);
  gate_.notify_all();
  return core::Ok{};
}

void ThreadExecutive::install_stop_signal() {
  stop_signal_ = options_.stop_signal != 0 ? options_.stop_signal : SIGRTMIN;
  struct sigaction current{};
  if (sigaction(stop_signal_, nullptr, &current) != 0) {
    warn("rtos_sim: signal " + std::to_string(stop_signal_) + " unusable: " + errno_text(errno) +
         "; periodic threads notice a stop only at their next release");
    stop_signal_ = 0;
    return;
  }
  if (current.sa_handler != SIG_DFL && current.sa_handler != SIG_IGN) return;  // the app's handler will do
  struct sigaction action{};
  action.sa_handler = &on_stop_signal;
  action.sa_flags = SA_RESTART;  // other syscalls in tasks restart; clock_nanosleep always returns EINTR
  sigemptyset(&action.sa_mask);
  if (sigaction(stop_signal_, &action, nullptr) != 0) {
    warn("rtos_sim: cannot install a handler for signal " + std::to_string(stop_signal_) + ": " +
         errno_text(errno) + "; periodic threads notice a stop only at their next release");
    stop_signal_ = 0;
  }
}

void ThreadExecutive::apply_scheduling() {
  if (options_.realtime && !workers_.empty()) {
    std::vector<int> priorities;
    for (const auto& w : workers_) priorities.push_back(w->spec.priority);
    const PriorityMap map =
        map_priorities(priorities, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
    if (map.compressed) warn("rtos_sim: more distinct priorities than SCHED_FIFO levels; the top ones share one");
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      sched_param param{};
      param.sched_priority = map.levels[i];
      const int rc = pthread_setschedparam(workers_[i]->thread, SCHED_FIFO, &param);
      if (rc == 0) continue;
      // The same refusal would repeat for every thread: report it once and keep normal scheduling.
      warn("rtos_sim: SCHED_FIFO for task '" + std::string(workers_[i]->spec.task->name()) +
           "' refused: " + errno_text(rc) + "; running with normal scheduling");
      if (rc == EPERM) break;
    }
  }
  for (const auto& w : workers_) {
    if (w->spec.cpu < 0) continue;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(w->spec.cpu), &set);
    const int rc = pthread_setaffinity_np(w->thread, sizeof set, &set);
    if (rc != 0) {
      warn("rtos_sim: task '" + std::string(w->spec.task->name()) + "' cannot be pinned to cpu " +
           std::to_string(w->spec.cpu) + ": " + errno_text(rc) + "; it may run on any CPU");
    }
  }
}

void* ThreadExecutive::thread_main(void* arg) {
  Worker& w = *static_cast<Worker*>(arg);
  ThreadExecutive& self = *w.owner;
  // Inherited masks (daemons often block signals for sigwait) must not hide the stop signal.
  if (self.stop_signal_ != 0) {
    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, self.stop_signal_);
    pthread_sigmask(SIG_UNBLOCK, &mask, nullptr);
  }
  while (self.gate_.load(std::memory_order_acquire) == 0) self.gate_.wait(0, std::memory_order_acquire);
  if (w.spec.kind == TaskKind::periodic) {
    self.run_periodic(w);
  } else {
    self.run_event(w);
  }
  w.exited.store(true, std::memory_order_release);
  return nullptr;
}

// False when a stop was requested before t was reached.
bool ThreadExecutive::sleep_until(Timestamp t) const {
  const timespec ts = to_timespec(t);
  for (;;) {
    if (stop_.load(std::memory_order_acquire)) return false;
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc != EINTR) return !stop_.load(std::memory_order_acquire);
  }
}

void ThreadExecutive::run_periodic(Worker& w) {
  const Timestamp base = Timestamp{start_ns_.load(std::memory_order_acquire)} + w.spec.offset;
  const std::int64_t period = w.spec.period.ns;
  std::int64_t k = 0;
  while (sleep_until(base + Duration{period * k})) {
    const Timestamp finished = run_job(w, base + Duration{period * k});
    ++k;
    // Releases that passed while the job ran got no job of their own (one released exactly at
    // completion still runs, as in SimExecutive).
    const Timestamp next = base + Duration{period * k};
    if (next < finished) {
      const std::int64_t passed = ((finished - next).ns + period - 1) / period;
      w.stats.on_skipped_releases(static_cast<std::uint64_t>(passed));
      k += passed;
      w.published.publish(w.stats.stats());
    }
  }
}

void ThreadExecutive::run_event(Worker& w) {
  std::uint32_t seen = 0;
  for (;;) {
    w.wakes.wait(seen, std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    const std::uint32_t now_seen = w.wakes.load(std::memory_order_acquire);
    const std::int64_t release = w.pending_release_ns.exchange(kNoRelease, std::memory_order_acq_rel);
    const std::uint32_t fresh = now_seen - seen;
    seen = now_seen;
    if (release == kNoRelease) {
      // Those wakes came before the previous job started and were coalesced into it.
      w.stats.on_skipped_releases(fresh);
      w.published.publish(w.stats.stats());
      continue;
    }
    if (fresh > 1) w.stats.on_skipped_releases(fresh - 1);
    run_job(w, Timestamp{release});
  }
}

// Runs one job released at `release`; returns its completion time.
Timestamp ThreadExecutive::run_job(Worker& w, Timestamp release) {
  const Timestamp started = clock_.now();
  w.stats.on_release();
  w.stats.on_start(started - release);
  w.spec.task->step(started);
  const Timestamp finished = clock_.now();
  w.stats.on_executed(finished - started);
  w.stats.on_complete(finished - release);
  if (finished > release + w.deadline) w.stats.on_deadline_miss();
  w.published.publish(w.stats.stats());
  return finished;
}

void ThreadExecutive::wake(TaskId task) {
  if (task >= workers_.size()) return;
  Worker& w = *workers_[task];
  if (w.spec.kind != TaskKind::event) return;
  // Only the first wake since the last job started sets the release time.
  std::int64_t expected = kNoRelease;
  w.pending_release_ns.compare_exchange_strong(expected, clock_.now().ns, std::memory_order_acq_rel,
                                               std::memory_order_relaxed);
  w.wakes.fetch_add(1, std::memory_order_release);
  w.wakes.notify_one();
}

void ThreadExecutive::request_stop() {
  stop_.store(true, std::memory_order_release);
  // A stop before the gate opened must not leave threads waiting at it.
  gate_.store(1, std::memory_order_release);
  gate_.notify_all();
  for (auto& w : workers_) {
    if (w->spec.kind == TaskKind::event) {
      w->wakes.fetch_add(1, std::memory_order_release);
      w->wakes.notify_all();
    } else if (w->created && stop_signal_ != 0) {
      pthread_kill(w->thread, stop_signal_);
    }
  }
}

void ThreadExecutive::join() {
  if (joined_ || !started_) return;
  constexpr timespec kRetry{0, 5000000};  // 5 ms
  for (auto& w : workers_) {
    if (!w->created) continue;
    // The signal can land just before a thread enters clock_nanosleep; repeat it until the thread is out.
    while (!w->exited.load(std::memory_order_acquire)) {
      if (stop_.load(std::memory_order_acquire) && w->spec.kind == TaskKind::periodic && stop_signal_ != 0) {
        pthread_kill(w->thread, stop_signal_);
      }
      clock_nanosleep(CLOCK_MONOTONIC, 0, &kRetry, nullptr);
    }
    pthread_join(w->thread, nullptr);
  }
  joined_ = true;
}

}  // namespace strata::rtos_sim

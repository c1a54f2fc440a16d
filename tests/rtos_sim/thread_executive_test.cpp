// ThreadExecutive on real threads. Nothing here asserts on timing: only that jobs ran, wakes were
// delivered, stop/join finish and the statistics add up. Waits poll with a generous bound so a broken
// build fails instead of hanging.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <thread>

#include "strata/core/clock.hpp"
#include "strata/rtos_sim/thread_executive.hpp"
#include "test_tasks.hpp"

namespace strata::rtos_sim {
namespace {

using namespace core::literals;
using core::Duration;
using core::TaskId;
using testing::CountingTask;

// Polls until pred() holds; false after a minute (far beyond any scheduling noise, even under qemu).
bool eventually(const std::function<bool()>& pred) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

constexpr ThreadOptions kPlain{.realtime = false, .lock_memory = false};

TaskSpec periodic(core::Task& task, Duration period, int priority) {
  TaskSpec s;
  s.task = &task;
  s.period = period;
  s.priority = priority;
  return s;
}

TaskSpec event(core::Task& task, int priority) {
  TaskSpec s;
  s.task = &task;
  s.kind = TaskKind::event;
  s.deadline = 1_s;
  s.priority = priority;
  return s;
}

TEST(ThreadExecutive, PeriodicTasksRunAndStopCleanly) {
  core::MonotonicClock clock;
  ThreadExecutive exec(clock, kPlain);
  CountingTask fast("fast"), slow("slow");
  const TaskId f = exec.add_task(periodic(fast, 1_ms, 2)).value();
  const TaskId s = exec.add_task(periodic(slow, 3_ms, 1)).value();
  ASSERT_TRUE(exec.start().ok());
  EXPECT_TRUE(eventually([&] { return exec.stats(f).completions >= 5 && exec.stats(s).completions >= 3; }));
  exec.request_stop();
  exec.join();

  // After join the snapshot is final and consistent with the tasks' own counts.
  for (const auto& [id, task] : {std::pair{f, &fast}, std::pair{s, &slow}}) {
    const TaskStats st = exec.stats(id);
    EXPECT_EQ(st.completions, task->runs());
    EXPECT_EQ(st.releases, st.completions + st.skipped_releases);
    EXPECT_GE(st.worst_response, st.best_response);
    EXPECT_GE(st.busy.ns, 0);
  }
  EXPECT_GT(exec.elapsed(), Duration{});
  EXPECT_EQ(exec.task_name(f), "fast");
}

TEST(ThreadExecutive, EventTaskRunsAfterWake) {
  core::MonotonicClock clock;
  ThreadExecutive exec(clock, kPlain);
  CountingTask handler("handler");
  const TaskId h = exec.add_task(event(handler, 1)).value();
  ASSERT_TRUE(exec.start().ok());
  exec.wake(h);
  ASSERT_TRUE(eventually([&] { return exec.stats(h).completions == 1; }));
  exec.wake(h);
  ASSERT_TRUE(eventually([&] { return exec.stats(h).completions == 2; }));
  exec.request_stop();
  exec.join();
  EXPECT_EQ(handler.runs(), 2u);
  EXPECT_EQ(exec.stats(h).releases, 2u);
  EXPECT_EQ(exec.stats(h).skipped_releases, 0u);
}

TEST(ThreadExecutive, BurstsOfWakesAreCoalescedNotLost) {
  core::MonotonicClock clock;
  ThreadExecutive exec(clock, kPlain);
  CountingTask handler("handler");
  const TaskId h = exec.add_task(event(handler, 1)).value();
  ASSERT_TRUE(exec.start().ok());
  constexpr int kWakes = 1000;
  for (int i = 0; i < kWakes; ++i) exec.wake(h);
  // Every wake is accounted for: it either got a job or was folded into one.
  ASSERT_TRUE(eventually([&] { return exec.stats(h).releases == kWakes; }));
  exec.request_stop();
  exec.join();
  const TaskStats st = exec.stats(h);
  EXPECT_GE(st.completions, 1u);
  EXPECT_EQ(st.completions + st.skipped_releases, static_cast<std::uint64_t>(kWakes));
  EXPECT_EQ(handler.runs(), st.completions);
}

TEST(ThreadExecutive, StopWakesSleepingAndWaitingThreads) {
  core::MonotonicClock clock;
  ThreadExecutive exec(clock, kPlain);
  CountingTask hourly("hourly"), idle("idle");
  TaskSpec late = periodic(hourly, 3600_s, 1);
  late.offset = 3600_s;  // never released during the test: the thread is asleep in clock_nanosleep
  exec.add_task(late).value();
  exec.add_task(event(idle, 1)).value();
  ASSERT_TRUE(exec.start().ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  exec.request_stop();
  exec.join();  // returns only if both threads were woken
  EXPECT_EQ(hourly.runs(), 0u);
  EXPECT_EQ(idle.runs(), 0u);
}

TEST(ThreadExecutive, StartsWithRealtimeRequestedWhetherOrNotPermitted) {
  core::MonotonicClock clock;
  ThreadExecutive exec(clock, ThreadOptions{.realtime = true, .lock_memory = false});
  CountingTask tick("tick");
  TaskSpec spec = periodic(tick, 2_ms, 5);
  spec.cpu = 0;
  const TaskId t = exec.add_task(spec).value();
  ASSERT_TRUE(exec.start().ok());
  // SCHED_FIFO may or may not be permitted here; either way the task runs and any refusal is explained.
  for (const std::string& w : exec.warnings()) {
    EXPECT_NE(w.find("rtos_sim"), std::string::npos) << w;
    std::printf("start() warning: %s\n", w.c_str());  // for the log: what this host refused
  }
  EXPECT_TRUE(eventually([&] { return exec.stats(t).completions >= 3; }));
  exec.request_stop();
  exec.join();
}

TEST(ThreadExecutive, StatsAreReadableFromOtherThreadsWhileRunning) {
  core::MonotonicClock clock;
  ThreadExecutive exec(clock, kPlain);
  TaskId producer_id = 0, consumer_id = 0;
  std::atomic<std::uint64_t> seen_by_monitor{0};
  CountingTask consumer("consumer");
  CountingTask producer("producer", [&](core::Timestamp) { exec.wake(consumer_id); });
  CountingTask monitor("monitor", [&](core::Timestamp) {
    // A task reading another task's stats while it runs.
    seen_by_monitor.store(exec.stats(consumer_id).completions, std::memory_order_relaxed);
  });
  producer_id = exec.add_task(periodic(producer, 1_ms, 3)).value();
  consumer_id = exec.add_task(event(consumer, 2)).value();
  exec.add_task(periodic(monitor, 2_ms, 1)).value();
  ASSERT_TRUE(exec.start().ok());
  // The main thread reads too, continuously: each snapshot is internally consistent.
  ASSERT_TRUE(eventually([&] {
    const TaskStats st = exec.stats(consumer_id);
    EXPECT_LE(st.completions + st.skipped_releases, st.releases);
    EXPECT_GE(st.total_response, st.worst_response);
    return st.completions >= 20 && seen_by_monitor.load(std::memory_order_relaxed) > 0;
  }));
  exec.request_stop();
  exec.join();
  EXPECT_GE(exec.stats(producer_id).completions, 20u);
}

TEST(ThreadExecutive, ATaskCanRequestTheStop) {
  core::MonotonicClock clock;
  ThreadExecutive exec(clock, kPlain);
  CountingTask other("other");
  CountingTask quitter("quitter", [&](core::Timestamp) { exec.request_stop(); });
  exec.add_task(periodic(other, 1_ms, 1)).value();
  exec.add_task(periodic(quitter, 1_ms, 2)).value();
  ASSERT_TRUE(exec.start().ok());
  ASSERT_TRUE(eventually([&] { return exec.stop_requested(); }));
  exec.join();
  EXPECT_GE(quitter.runs(), 1u);
}

TEST(ThreadExecutive, StartUpErrorsAndDestructorCleanup) {
  core::MonotonicClock clock;
  CountingTask t("t");
  {
    ThreadExecutive exec(clock, kPlain);
    ASSERT_TRUE(exec.add_task(periodic(t, 1_ms, 1)).ok());
    TaskSpec bad = periodic(t, 1_ms, 1);
    bad.cpu = 1 << 20;
    EXPECT_FALSE(exec.add_task(bad).ok());
    ASSERT_TRUE(exec.start().ok());
    EXPECT_FALSE(exec.start().ok());
    EXPECT_FALSE(exec.add_task(periodic(t, 1_ms, 1)).ok());
    // Leaving the scope without request_stop/join: the destructor stops and joins.
  }
  SUCCEED();
}

}  // namespace
}  // namespace strata::rtos_sim

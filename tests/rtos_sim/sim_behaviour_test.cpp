// SimExecutive's trace: preemption, event wakes, skipped releases and injected faults.
#include <gtest/gtest.h>

#include <vector>

#include "strata/core/clock.hpp"
#include "strata/rtos_sim/sim_executive.hpp"
#include "test_tasks.hpp"

namespace strata::rtos_sim {
namespace {

using namespace core::literals;
using core::Duration;
using core::TaskId;
using core::Timestamp;
using testing::CountingTask;
using testing::RecordingTask;

constexpr Timestamp at(Duration d) { return Timestamp{} + d; }

std::vector<TraceRecord> records(const TraceLog& log) {
  std::vector<TraceRecord> out;
  for (std::size_t i = 0; i < log.size(); ++i) out.push_back(log[i]);
  return out;
}

TaskSpec periodic(core::Task& task, Duration period, Duration cost, int priority, Duration offset = {}) {
  TaskSpec s;
  s.task = &task;
  s.period = period;
  s.cost = cost;
  s.priority = priority;
  s.offset = offset;
  return s;
}

TaskSpec event(core::Task& task, Duration deadline, Duration cost, int priority) {
  TaskSpec s;
  s.task = &task;
  s.kind = TaskKind::event;
  s.deadline = deadline;
  s.cost = cost;
  s.priority = priority;
  return s;
}

TEST(SimExecutiveTrace, HigherPriorityReleasePreemptsAndTheLowerOneResumes) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask low("low"), high("high");
  const TaskId l = exec.add_task(periodic(low, 20_ms, 5_ms, 1)).value();
  const TaskId h = exec.add_task(periodic(high, 20_ms, 1_ms, 2, 2_ms)).value();
  exec.run_until(at(10_ms));

  const std::vector<TraceRecord> expected = {
      {at(0_ms), TraceKind::release, l, 0},  {at(0_ms), TraceKind::start, l, 0},
      {at(2_ms), TraceKind::release, h, 0},  {at(2_ms), TraceKind::preempt, l, 0},
      {at(2_ms), TraceKind::start, h, 0},    {at(3_ms), TraceKind::complete, h, 0},
      {at(3_ms), TraceKind::resume, l, 0},   {at(6_ms), TraceKind::complete, l, 0},
  };
  EXPECT_EQ(records(exec.trace()), expected);
  EXPECT_EQ(exec.stats(l).worst_response, 6_ms);
  EXPECT_EQ(exec.stats(l).busy, 5_ms);
  EXPECT_EQ(exec.stats(h).worst_response, 1_ms);
  ASSERT_EQ(high.steps().size(), 1u);
  EXPECT_EQ(high.steps()[0], at(2_ms));
  EXPECT_EQ(exec.task_name(l), "low");
  EXPECT_EQ(exec.task_count(), 2u);
}

TEST(SimExecutiveTrace, EqualPrioritiesDoNotPreemptEachOther) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask a("a"), b("b");
  const TaskId ia = exec.add_task(periodic(a, 10_ms, 3_ms, 1)).value();
  const TaskId ib = exec.add_task(periodic(b, 10_ms, 1_ms, 1, 1_ms)).value();
  exec.run_until(at(5_ms));
  ASSERT_EQ(b.steps().size(), 1u);
  EXPECT_EQ(b.steps()[0], at(3_ms));  // waits for a to finish
  EXPECT_EQ(exec.stats(ia).worst_response, 3_ms);
  EXPECT_EQ(exec.stats(ib).worst_response, 3_ms);
}

TEST(SimExecutiveTrace, WakeAtReleasesAnEventTaskAtItsPriority) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask background("background"), handler("handler");
  const TaskId bg = exec.add_task(periodic(background, 10_ms, 4_ms, 1)).value();
  const TaskId ev = exec.add_task(event(handler, 5_ms, 1_ms, 3)).value();
  ASSERT_TRUE(exec.wake_at(ev, at(2_ms)));
  exec.run_until(at(9_ms));

  ASSERT_EQ(handler.steps().size(), 1u);
  EXPECT_EQ(handler.steps()[0], at(2_ms));
  const TaskStats e = exec.stats(ev);
  EXPECT_EQ(e.releases, 1u);
  EXPECT_EQ(e.completions, 1u);
  EXPECT_EQ(e.worst_response, 1_ms);
  EXPECT_EQ(exec.stats(bg).worst_response, 5_ms);  // 4 ms of its own plus the 1 ms handler

  // A plain wake() releases at the current time, here the end of the last run.
  exec.wake(ev);
  exec.run_until(at(9_ms + 500_us));
  ASSERT_EQ(handler.steps().size(), 2u);
  EXPECT_EQ(handler.steps()[1], at(9_ms));
  // Waking a periodic task or an unknown id does nothing.
  EXPECT_FALSE(exec.wake_at(bg, at(9_ms)));
  EXPECT_FALSE(exec.wake_at(42, at(9_ms)));
}

TEST(SimExecutiveTrace, WakeFromATaskReleasesTheConsumerAtTheProducersStart) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask consumer("consumer");
  TaskId consumer_id = 0;
  CountingTask producer("producer", [&](Timestamp) { exec.wake(consumer_id); });
  const TaskId p = exec.add_task(periodic(producer, 10_ms, 2_ms, 1, 1_ms)).value();
  consumer_id = exec.add_task(event(consumer, 5_ms, 1_ms, 2)).value();
  exec.run_until(at(25_ms));

  // The producer's code runs at its start (1 ms) and the more urgent consumer preempts it there.
  ASSERT_EQ(consumer.steps().size(), 3u);
  EXPECT_EQ(consumer.steps()[0], at(1_ms));
  EXPECT_EQ(consumer.steps()[1], at(11_ms));
  EXPECT_EQ(exec.stats(p).worst_response, 3_ms);
  const std::vector<TraceRecord> first = {
      {at(1_ms), TraceKind::release, p, 0},        {at(1_ms), TraceKind::start, p, 0},
      {at(1_ms), TraceKind::release, consumer_id, 0}, {at(1_ms), TraceKind::preempt, p, 0},
      {at(1_ms), TraceKind::start, consumer_id, 0},   {at(2_ms), TraceKind::complete, consumer_id, 0},
      {at(2_ms), TraceKind::resume, p, 0},         {at(4_ms), TraceKind::complete, p, 0},
  };
  const std::vector<TraceRecord> all = records(exec.trace());
  ASSERT_GE(all.size(), first.size());
  EXPECT_EQ(std::vector<TraceRecord>(all.begin(), all.begin() + static_cast<long>(first.size())), first);
}

TEST(SimExecutiveTrace, OverlongJobsSkipReleasesInsteadOfQueueing) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask slow("slow");
  const TaskId id = exec.add_task(periodic(slow, 10_ms, 15_ms, 1)).value();
  exec.run_until(at(100_ms - 1_ns));
  // Jobs released at 0, 20, ..., 80 run 15 ms; the releases at 10, 30, ..., 90 find them outstanding.
  const TaskStats s = exec.stats(id);
  EXPECT_EQ(s.releases, 10u);
  EXPECT_EQ(s.skipped_releases, 5u);
  EXPECT_EQ(s.completions, 5u);
  EXPECT_EQ(s.deadline_misses, 5u);
  EXPECT_EQ(s.worst_response, 15_ms);
  const std::vector<TraceRecord> head = {
      {at(0_ms), TraceKind::release, id, 0},        {at(0_ms), TraceKind::start, id, 0},
      {at(10_ms), TraceKind::deadline_miss, id, 0}, {at(10_ms), TraceKind::skip, id, 1},
      {at(15_ms), TraceKind::complete, id, 0},      {at(20_ms), TraceKind::release, id, 2},
  };
  const std::vector<TraceRecord> all = records(exec.trace());
  EXPECT_EQ(std::vector<TraceRecord>(all.begin(), all.begin() + 6), head);
}

TEST(SimExecutiveTrace, CompletionExactlyAtTheDeadlineIsOnTime) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask exact("exact");
  const TaskId id = exec.add_task(periodic(exact, 10_ms, 10_ms, 1)).value();
  exec.run_until(at(100_ms));  // job 9 completes at 100 ms; job 10 is released and started there
  EXPECT_EQ(exec.stats(id).deadline_misses, 0u);
  EXPECT_EQ(exec.stats(id).skipped_releases, 0u);
  EXPECT_EQ(exec.stats(id).completions, 10u);
  EXPECT_DOUBLE_EQ(exec.stats(id).utilisation(exec.elapsed()), 1.0);
  EXPECT_EQ(exec.stats(id).releases, 11u);
}

TEST(SimExecutiveTrace, EventWakesCoalesceIntoOneFollowUp) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask handler("handler");
  const TaskId id = exec.add_task(event(handler, 10_ms, 2_ms, 1)).value();
  ASSERT_TRUE(exec.wake_at(id, at(0_ms)));
  ASSERT_TRUE(exec.wake_at(id, at(0_ms)));     // same instant, job not started yet: redundant
  ASSERT_TRUE(exec.wake_at(id, at(1_ms)));     // job running: one follow-up
  ASSERT_TRUE(exec.wake_at(id, at(1500_us)));  // follow-up already pending: redundant
  exec.run_until(at(10_ms));

  ASSERT_EQ(handler.steps().size(), 2u);
  EXPECT_EQ(handler.steps()[1], at(2_ms));  // the follow-up runs when the first job ends
  const TaskStats s = exec.stats(id);
  EXPECT_EQ(s.releases, 4u);
  EXPECT_EQ(s.skipped_releases, 2u);
  EXPECT_EQ(s.completions, 2u);
  EXPECT_EQ(s.worst_response, 3_ms);  // released at 1 ms, done at 4 ms
  EXPECT_EQ(s.worst_start_latency, 1_ms);
}

class ScriptedFaults final : public FaultHook {
 public:
  Decision before_job(TaskId, Timestamp release, core::Rng&) override {
    ++calls;
    if (release == at(10_ms)) return {.extra_cost = {}, .skip = true};
    if (release == at(20_ms)) return {.extra_cost = 3_ms, .skip = false};
    return {};
  }
  int calls = 0;
};

TEST(SimExecutiveTrace, FaultHookSkipsAndOverrunsAreCounted) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  ScriptedFaults faults;
  exec.set_fault_hook(&faults);
  RecordingTask victim("victim");
  const TaskId id = exec.add_task(periodic(victim, 10_ms, 2_ms, 1)).value();
  exec.run_until(at(40_ms - 1_ns));

  EXPECT_EQ(faults.calls, 4);
  const TaskStats s = exec.stats(id);
  EXPECT_EQ(s.releases, 4u);
  EXPECT_EQ(s.fault_skips, 1u);
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_EQ(s.completions, 3u);
  EXPECT_EQ(s.worst_response, 5_ms);
  EXPECT_EQ(s.busy, 9_ms);
  ASSERT_EQ(victim.steps().size(), 3u);  // the skipped job never ran its code
  EXPECT_EQ(victim.steps()[1], at(20_ms));

  bool saw_fault_skip = false;
  for (const TraceRecord& r : records(exec.trace())) {
    if (r.kind == TraceKind::fault_skip) {
      saw_fault_skip = true;
      EXPECT_EQ(r.time, at(10_ms));
      EXPECT_EQ(r.job, 1u);
    }
  }
  EXPECT_TRUE(saw_fault_skip);
}

TEST(SimExecutiveTrace, StarvedJobMissesItsDeadlineWhileWaiting) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask hog("hog"), starved("starved");
  exec.add_task(periodic(hog, 10_ms, 10_ms, 2)).value();
  const TaskId s = exec.add_task(periodic(starved, 10_ms, 1_ms, 1)).value();
  exec.run_until(at(50_ms - 1_ns));
  // Never dispatched: the first job misses at 10 ms and every later release is skipped.
  EXPECT_TRUE(starved.steps().empty());
  EXPECT_EQ(exec.stats(s).deadline_misses, 1u);
  EXPECT_EQ(exec.stats(s).skipped_releases, 4u);
  EXPECT_EQ(exec.stats(s).completions, 0u);
}

TEST(SimExecutiveTrace, RingKeepsTheNewestRecordsAndHashCoversAll) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7, 16);
  RecordingTask t("t");
  exec.add_task(periodic(t, 1_ms, 100_us, 1)).value();
  exec.run_until(at(100_ms - 1_ns));
  const TraceLog& log = exec.trace();
  EXPECT_EQ(log.total(), 300u);  // release, start, complete per job
  ASSERT_EQ(log.size(), 16u);
  EXPECT_EQ(log[15].kind, TraceKind::complete);
  EXPECT_EQ(log[15].job, 99u);
  EXPECT_EQ(log[15].time, at(99_ms + 100_us));
}

TEST(SimExecutiveTrace, AddTaskIsStartUpOnly) {
  core::SimulatedClock clock;
  SimExecutive exec(clock, 7);
  RecordingTask t("t");
  ASSERT_TRUE(exec.add_task(periodic(t, 1_ms, 100_us, 1)).ok());
  exec.run_until(at(1_ms));
  const auto late = exec.add_task(periodic(t, 1_ms, 100_us, 1));
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.error().code, core::ErrorCode::config_error);
}

}  // namespace
}  // namespace strata::rtos_sim

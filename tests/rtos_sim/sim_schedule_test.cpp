// SimExecutive against schedules worked out by hand and by response-time analysis.
#include <gtest/gtest.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "strata/core/clock.hpp"
#include "strata/rtos_sim/sim_executive.hpp"
#include "test_tasks.hpp"

namespace strata::rtos_sim {
namespace {

using namespace core::literals;
using core::Duration;
using core::Timestamp;
using testing::RecordingTask;

struct CT {
  Duration cost;
  Duration period;
};

// Classic response-time analysis for rate-monotonic priorities (index 0 = most urgent):
// R = C_i + sum over j < i of ceil(R / T_j) * C_j, iterated to its fixed point.
Duration response_time(const std::vector<CT>& set, std::size_t i) {
  Duration r = set[i].cost;
  for (;;) {
    Duration next = set[i].cost;
    for (std::size_t j = 0; j < i; ++j) {
      const std::int64_t releases = (r.ns + set[j].period.ns - 1) / set[j].period.ns;
      next += set[j].cost * releases;
    }
    if (next == r) return r;
    r = next;
  }
}

class RateMonotonic : public ::testing::Test {
 protected:
  // Adds the set with rate-monotonic priorities: shorter period = more urgent.
  void add(const std::vector<CT>& set, Duration lowest_deadline = {}) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      tasks_.push_back(std::make_unique<RecordingTask>("t" + std::to_string(i)));
      TaskSpec spec;
      spec.task = tasks_.back().get();
      spec.period = set[i].period;
      spec.cost = set[i].cost;
      spec.priority = static_cast<int>(set.size() - i);
      if (i + 1 == set.size()) spec.deadline = lowest_deadline;
      ASSERT_TRUE(exec_.add_task(spec).ok());
    }
  }

  core::SimulatedClock clock_;
  SimExecutive exec_{clock_, 1};
  std::vector<std::unique_ptr<RecordingTask>> tasks_;
};

TEST_F(RateMonotonic, WorstResponseEqualsResponseTimeAnalysis) {
  const std::vector<CT> set = {{1_ms, 4_ms}, {2_ms, 6_ms}, {3_ms, 12_ms}};
  ASSERT_EQ(response_time(set, 0), 1_ms);
  ASSERT_EQ(response_time(set, 1), 3_ms);
  ASSERT_EQ(response_time(set, 2), 10_ms);
  add(set);

  exec_.run_until(Timestamp{} + 120_ms - 1_ns);  // ten hyperperiods of 12 ms

  for (core::TaskId id = 0; id < 3; ++id) {
    const TaskStats s = exec_.stats(id);
    EXPECT_EQ(s.worst_response, response_time(set, id)) << "task " << id;
    EXPECT_EQ(s.deadline_misses, 0u);
    EXPECT_EQ(s.skipped_releases, 0u);
    EXPECT_EQ(s.releases, static_cast<std::uint64_t>(Duration{120_ms}.ns / set[id].period.ns));
    EXPECT_EQ(s.completions, s.releases);
    // The synchronous release at 0 is the critical instant, so it gives the worst case every hyperperiod.
    EXPECT_EQ(s.busy, set[id].cost * static_cast<std::int64_t>(s.completions));
  }
  // Per 12 ms: T1 runs 3 ms, T2 4 ms, T3 3 ms -> 10 / 12 busy.
  Duration busy{};
  for (core::TaskId id = 0; id < 3; ++id) busy += exec_.stats(id).busy;
  EXPECT_EQ(busy, 100_ms);
  EXPECT_DOUBLE_EQ(exec_.stats(0).utilisation(120_ms), 0.25);
  EXPECT_NEAR(exec_.stats(1).utilisation(120_ms), 1.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(exec_.stats(2).utilisation(120_ms), 0.25);
  // Best case for T3: 0-1 T1, 1-3 T2, 3-4 T3, 4-5 T1, 5-6 T3, 6-8 T2, 8-9 T1, 9-10 T3 every time.
  EXPECT_EQ(exec_.stats(2).best_response, 10_ms);
  EXPECT_EQ(exec_.stats(2).mean_response(), 10_ms);
}

TEST_F(RateMonotonic, StepRunsAtTheJobsStartTime) {
  add({{1_ms, 4_ms}, {2_ms, 6_ms}, {3_ms, 12_ms}});
  exec_.run_until(Timestamp{} + 12_ms - 1_ns);
  // T3's only job starts at 3 ms (after T1 0-1 and T2 1-3); T2's jobs start at 1 and 6 ms.
  ASSERT_EQ(tasks_[2]->steps().size(), 1u);
  EXPECT_EQ(tasks_[2]->steps()[0], Timestamp{} + 3_ms);
  ASSERT_EQ(tasks_[1]->steps().size(), 2u);
  EXPECT_EQ(tasks_[1]->steps()[0], Timestamp{} + 1_ms);
  EXPECT_EQ(tasks_[1]->steps()[1], Timestamp{} + 6_ms);
  EXPECT_EQ(exec_.stats(2).start_jitter, 0_ms);
  EXPECT_EQ(exec_.stats(1).start_jitter, 1_ms);  // starts 1 ms after release, then on time
  EXPECT_EQ(clock_.now(), Timestamp{} + 12_ms - 1_ns);
  EXPECT_EQ(exec_.elapsed(), 12_ms - 1_ns);
}

TEST_F(RateMonotonic, ConstrainedDeadlineBelowResponseMissesOncePerHyperperiod) {
  // R3 = 10 ms, so a 9 ms deadline is missed by the job of every hyperperiod.
  add({{1_ms, 4_ms}, {2_ms, 6_ms}, {3_ms, 12_ms}}, 9_ms);
  exec_.run_until(Timestamp{} + 120_ms - 1_ns);
  const TaskStats s = exec_.stats(2);
  EXPECT_EQ(s.deadline_misses, 10u);
  EXPECT_EQ(s.completions, 10u);  // late jobs still complete
  EXPECT_EQ(s.worst_response, 10_ms);
}

TEST_F(RateMonotonic, OverloadedSetMissesAKnownNumberOfDeadlines) {
  // U = 2/4 + 2/6 + 3/12 = 13/12. Worked by hand; the pattern repeats every 24 ms:
  //   0-2 T1, 2-4 T2, 4-6 T1, 6-8 T2, 8-10 T1, 10-12 T3 (2 of 3 ms done)
  //   12: T3 misses its deadline and its release at 12 is skipped (job 0 still outstanding)
  //   12-14 T1, 14-16 T2, 16-18 T1, 18-20 T2, 20-22 T1, 22-23 T3 completes (response 23 ms), 23-24 idle
  const std::vector<CT> set = {{2_ms, 4_ms}, {2_ms, 6_ms}, {3_ms, 12_ms}};
  add(set);
  exec_.run_until(Timestamp{} + 240_ms - 1_ns);

  const TaskStats t3 = exec_.stats(2);
  EXPECT_EQ(t3.releases, 20u);
  EXPECT_EQ(t3.deadline_misses, 10u);
  EXPECT_EQ(t3.skipped_releases, 10u);
  EXPECT_EQ(t3.completions, 10u);
  EXPECT_EQ(t3.worst_response, 23_ms);
  EXPECT_EQ(t3.best_response, 23_ms);
  EXPECT_EQ(t3.busy, 30_ms);

  for (core::TaskId id = 0; id < 2; ++id) {
    const TaskStats s = exec_.stats(id);
    EXPECT_EQ(s.deadline_misses, 0u);
    EXPECT_EQ(s.skipped_releases, 0u);
    EXPECT_EQ(s.worst_response, response_time(set, id));
  }
  // 23 of every 24 ms busy.
  const Duration busy = exec_.stats(0).busy + exec_.stats(1).busy + t3.busy;
  EXPECT_EQ(busy, 230_ms);
  EXPECT_EQ(exec_.stats(0).busy, 120_ms);
  EXPECT_EQ(exec_.stats(1).busy, 80_ms);
}

TEST_F(RateMonotonic, OffsetsShiftReleasesWithoutDrift) {
  RecordingTask task("offset");
  TaskSpec spec;
  spec.task = &task;
  spec.period = 3_ms;
  spec.offset = 1_ms;
  spec.cost = 1_us;
  ASSERT_TRUE(exec_.add_task(spec).ok());
  exec_.run_until(Timestamp{} + 1_s);
  ASSERT_EQ(task.steps().size(), 334u);  // 1, 4, ..., 999 ms
  for (std::size_t k = 0; k < task.steps().size(); ++k) {
    EXPECT_EQ(task.steps()[k], Timestamp{} + 1_ms + 3_ms * static_cast<std::int64_t>(k));
  }
}

}  // namespace
}  // namespace strata::rtos_sim

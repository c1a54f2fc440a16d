// The building blocks: spec validation, the release queue, priority mapping, statistics.
#include <gtest/gtest.h>

#include <vector>

#include "strata/core/random.hpp"
#include "strata/rtos_sim/event_queue.hpp"
#include "strata/rtos_sim/priority_map.hpp"
#include "strata/rtos_sim/stats_accumulator.hpp"
#include "strata/rtos_sim/task_spec.hpp"
#include "test_tasks.hpp"

namespace strata::rtos_sim {
namespace {

using namespace core::literals;
using core::Timestamp;

TEST(TaskSpecValidation, AcceptsSensibleSpecsAndNamesTheTaskInErrors) {
  testing::CountingTask task("gnss");
  TaskSpec ok;
  ok.task = &task;
  ok.period = 10_ms;
  EXPECT_TRUE(validate_spec(ok).ok());
  EXPECT_EQ(effective_deadline(ok), 10_ms);

  TaskSpec no_task = ok;
  no_task.task = nullptr;
  EXPECT_EQ(validate_spec(no_task).error().code, core::ErrorCode::invalid_argument);

  TaskSpec no_period = ok;
  no_period.period = {};
  const auto bad = validate_spec(no_period);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("'gnss'"), std::string::npos) << bad.error().message;

  TaskSpec long_deadline = ok;
  long_deadline.deadline = 11_ms;
  EXPECT_FALSE(validate_spec(long_deadline).ok());

  TaskSpec negative_cost = ok;
  negative_cost.cost = -1_ms;
  EXPECT_FALSE(validate_spec(negative_cost).ok());

  TaskSpec event_without_deadline = ok;
  event_without_deadline.kind = TaskKind::event;
  event_without_deadline.period = {};
  EXPECT_FALSE(validate_spec(event_without_deadline).ok());
  event_without_deadline.deadline = 1_ms;
  EXPECT_TRUE(validate_spec(event_without_deadline).ok());

  TaskSpec bad_cpu = ok;
  bad_cpu.cpu = -2;
  EXPECT_FALSE(validate_spec(bad_cpu).ok());
}

TEST(EventQueue, PopsByTimeThenPriorityThenInsertionOrder) {
  EventQueue<8> q;
  const Timestamp t0{}, t1 = Timestamp{} + 1_ms;
  ASSERT_TRUE(q.push({t1, 5, 0, 0, 0}));
  ASSERT_TRUE(q.push({t0, 1, 0, 1, 0}));
  ASSERT_TRUE(q.push({t0, 3, 0, 2, 0}));
  ASSERT_TRUE(q.push({t0, 3, 0, 3, 0}));
  ASSERT_TRUE(q.push({t1, 9, 0, 4, 0}));
  std::vector<core::TaskId> order;
  while (!q.empty()) order.push_back(q.pop().task);
  EXPECT_EQ(order, (std::vector<core::TaskId>{2, 3, 1, 4, 0}));
}

TEST(EventQueue, RefusesToGrowPastItsCapacity) {
  EventQueue<2> q;
  EXPECT_TRUE(q.push({}));
  EXPECT_TRUE(q.push({}));
  EXPECT_TRUE(q.full());
  EXPECT_FALSE(q.push({}));
  EXPECT_EQ(q.size(), 2u);
}

TEST(EventQueue, StaysOrderedUnderManyRandomPushes) {
  EventQueue<512> q;
  core::Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    ASSERT_TRUE(q.push({Timestamp{static_cast<std::int64_t>(rng.below(50))}, static_cast<int>(rng.below(4)), 0,
                        0, 0}));
  }
  SimEvent prev = q.pop();
  while (!q.empty()) {
    const SimEvent next = q.pop();
    EXPECT_FALSE(EventQueue<512>::before(next, prev));
    prev = next;
  }
}

TEST(PriorityMap, KeepsOrderAndTiesFromTheBottomOfTheRange) {
  const std::vector<int> prios = {10, -3, 10, 7};
  const PriorityMap m = map_priorities(prios, 1, 99);
  EXPECT_EQ(m.levels, (std::vector<int>{3, 1, 3, 2}));
  EXPECT_FALSE(m.compressed);
}

TEST(PriorityMap, CompressesWhenTheRangeIsTooSmall) {
  const std::vector<int> prios = {1, 2, 3, 4};
  const PriorityMap m = map_priorities(prios, 10, 11);
  EXPECT_EQ(m.levels, (std::vector<int>{10, 11, 11, 11}));
  EXPECT_TRUE(m.compressed);
}

TEST(StatsAccumulator, TracksExtremesMeanAndJitter) {
  StatsAccumulator acc;
  EXPECT_EQ(acc.stats().best_response, 0_ms);
  acc.on_release();
  acc.on_start(2_ms);
  acc.on_complete(5_ms);
  acc.on_release();
  acc.on_start(500_us);
  acc.on_complete(3_ms);
  acc.on_skipped_releases(3);
  const TaskStats s = acc.stats();
  EXPECT_EQ(s.releases, 5u);
  EXPECT_EQ(s.skipped_releases, 3u);
  EXPECT_EQ(s.worst_response, 5_ms);
  EXPECT_EQ(s.best_response, 3_ms);
  EXPECT_EQ(s.mean_response(), 4_ms);
  EXPECT_EQ(s.start_jitter, 1500_us);
  EXPECT_EQ(s.worst_start_latency, 2_ms);
}

}  // namespace
}  // namespace strata::rtos_sim

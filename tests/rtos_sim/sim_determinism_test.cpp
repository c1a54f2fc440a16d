// Same seed and inputs -> the same schedule, bit for bit; and a long run allocates nothing.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "strata/core/alloc_guard.hpp"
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

// Random stalls and overruns drawn from the executive's RNG.
class RandomFaults final : public FaultHook {
 public:
  Decision before_job(TaskId, Timestamp, core::Rng& rng) override {
    if (rng.bernoulli(0.02)) return {.extra_cost = {}, .skip = true};
    if (rng.bernoulli(0.05)) return {.extra_cost = Duration{static_cast<std::int64_t>(rng.below(3000000))}, .skip = false};
    return {};
  }
};

// A mixed, heavily loaded set: jittered periodic tasks, a producer waking an event consumer, and random
// external wakes, so that preemption, skips, misses and coalescing all occur.
class Scenario {
 public:
  explicit Scenario(std::uint64_t seed) : exec_(clock_, seed) {
    exec_.set_fault_hook(&faults_);
    add_periodic("imu", 1_ms, 200_us, 100_us, 10);
    add_periodic("fusion", 5_ms, 1500_us, 1_ms, 8);
    add_periodic("mapper", 20_ms, 6_ms, 4_ms, 2, 3_ms);
    add_periodic("logger", 50_ms, 8_ms, 2_ms, 1);
    TaskSpec consumer;
    consumer.task = add_task("consumer");
    consumer.kind = TaskKind::event;
    consumer.deadline = 2_ms;
    consumer.cost = 300_us;
    consumer.cost_jitter = 200_us;
    consumer.priority = 9;
    consumer_ = exec_.add_task(consumer).value();
    TaskSpec producer;
    producer.task = add_task("producer", [this](Timestamp) { exec_.wake(consumer_); });
    producer.period = 4_ms;
    producer.cost = 250_us;
    producer.cost_jitter = 500_us;
    producer.priority = 7;
    producer_ = exec_.add_task(producer).value();
  }

  // Runs in 10 ms slices with a random external wake of the consumer in each.
  void run(Duration total) {
    const Timestamp end = Timestamp{} + total;
    while (exec_.now() < end) {
      const Timestamp slice_end = exec_.now() + 10_ms;
      const Duration offset{static_cast<std::int64_t>(exec_.rng().below(10000000))};
      exec_.wake_at(consumer_, exec_.now() + offset);
      exec_.run_until(slice_end);
    }
  }

  std::vector<TaskStats> all_stats() const {
    std::vector<TaskStats> out;
    for (TaskId id = 0; id < exec_.task_count(); ++id) out.push_back(exec_.stats(id));
    return out;
  }

  SimExecutive& exec() { return exec_; }
  TaskId consumer() const { return consumer_; }

 private:
  core::Task* add_task(std::string name, std::function<void(Timestamp)> on_step = {}) {
    tasks_.push_back(std::make_unique<CountingTask>(std::move(name), std::move(on_step)));
    return tasks_.back().get();
  }
  void add_periodic(std::string name, Duration period, Duration cost, Duration jitter, int priority,
                    Duration offset = {}) {
    TaskSpec s;
    s.task = add_task(std::move(name));
    s.period = period;
    s.cost = cost;
    s.cost_jitter = jitter;
    s.priority = priority;
    s.offset = offset;
    ASSERT_TRUE(exec_.add_task(s).ok());
  }

  core::SimulatedClock clock_;
  RandomFaults faults_;
  std::vector<std::unique_ptr<CountingTask>> tasks_;
  SimExecutive exec_;
  TaskId consumer_ = 0;
  TaskId producer_ = 0;
};

TEST(SimExecutiveDeterminism, SameSeedGivesTheSameTraceAndStats) {
  auto a = std::make_unique<Scenario>(42);
  auto b = std::make_unique<Scenario>(42);
  a->run(2_s);
  b->run(2_s);
  EXPECT_EQ(a->exec().trace_hash(), b->exec().trace_hash());
  EXPECT_EQ(a->exec().trace().total(), b->exec().trace().total());
  EXPECT_EQ(a->all_stats(), b->all_stats());

  // The scenario really exercises the interesting paths.
  std::uint64_t misses = 0, skips = 0, fault_skips = 0, overruns = 0;
  for (const TaskStats& s : a->all_stats()) {
    misses += s.deadline_misses;
    skips += s.skipped_releases;
    fault_skips += s.fault_skips;
    overruns += s.overruns;
  }
  EXPECT_GT(misses, 0u);
  EXPECT_GT(skips, 0u);
  EXPECT_GT(fault_skips, 0u);
  EXPECT_GT(overruns, 0u);
  EXPECT_GT(a->exec().stats(a->consumer()).completions, 0u);
}

TEST(SimExecutiveDeterminism, DifferentSeedGivesADifferentTrace) {
  auto a = std::make_unique<Scenario>(42);
  auto b = std::make_unique<Scenario>(43);
  a->run(500_ms);
  b->run(500_ms);
  EXPECT_NE(a->exec().trace_hash(), b->exec().trace_hash());
}

TEST(SimExecutiveDeterminism, HashIsStableAcrossPlatforms) {
  // A fixed trace has a fixed hash on every platform and compiler.
  TraceLog a(4), b(4);
  const TraceRecord r{Timestamp{} + 1_ms, TraceKind::start, 3, 7};
  a.record(r);
  b.record(r);
  EXPECT_EQ(a.hash(), b.hash());
  TraceLog empty(4);
  EXPECT_EQ(empty.hash(), 0xcbf29ce484222325ull);  // the FNV-1a offset basis
  EXPECT_NE(a.hash(), empty.hash());
}

// Pinned from an x86-64 run and checked under qemu-aarch64: the RNG, the cost draws and the hash are
// platform-independent. A deliberate change to the scheduling semantics changes this value.
TEST(SimExecutiveDeterminism, GoldenHashIsTheSameOnEveryPlatform) {
  auto scenario = std::make_unique<Scenario>(42);
  scenario->run(500_ms);
  EXPECT_EQ(scenario->exec().trace().total(), 3683u);
  EXPECT_EQ(scenario->exec().trace_hash(), 0x44e14334ee9dc82eull);
}

TEST(SimExecutiveAllocation, HundredSimulatedSecondsAllocateNothing) {
  auto scenario = std::make_unique<Scenario>(7);
  scenario->run(100_ms);  // warm up: the first dispatches, any lazy statics
  std::uint64_t allocations = 0;
  {
    const core::ScopedAllocationFreeze freeze;
    scenario->run(100_s);
    allocations = freeze.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(scenario->exec().trace().total(), 100000u);
}

}  // namespace
}  // namespace strata::rtos_sim

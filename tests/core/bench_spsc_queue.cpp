// Throughput of core::SpscQueue against boost::lockfree::spsc_queue, in the same run, with the same
// item type, capacity and two-thread ping of 1M items per iteration.
#include <benchmark/benchmark.h>

#include <boost/lockfree/spsc_queue.hpp>
#include <cstdint>
#include <thread>

#include "strata/core/spsc_queue.hpp"

namespace {

constexpr std::size_t kCapacity = 1024;
constexpr std::uint64_t kItems = 1'000'000;

struct Sample {  // the size of an IMU sample: time + 6 floats + counters
  std::int64_t time_ns;
  float values[6];
  std::uint32_t errors;
  std::uint32_t sequence;
};

template <typename Push, typename Pop>
void run_two_threads(benchmark::State& state, Push push, Pop pop) {
  std::uint64_t checksum = 0;
  for (auto _ : state) {
    std::thread producer([&] {
      for (std::uint64_t i = 0; i < kItems; ++i) {
        const Sample s{static_cast<std::int64_t>(i), {}, 0, static_cast<std::uint32_t>(i)};
        while (!push(s)) {
        }
      }
    });
    Sample s{};
    for (std::uint64_t received = 0; received < kItems;) {
      if (pop(s)) {
        checksum += s.sequence;
        ++received;
      }
    }
    producer.join();
  }
  benchmark::DoNotOptimize(checksum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kItems));
}

void BM_StrataSpscQueue(benchmark::State& state) {
  static strata::core::SpscQueue<Sample, kCapacity> q;
  run_two_threads(state, [](const Sample& s) { return q.try_push(s); }, [](Sample& s) { return q.try_pop(s); });
}

void BM_BoostSpscQueue(benchmark::State& state) {
  static boost::lockfree::spsc_queue<Sample, boost::lockfree::capacity<kCapacity>> q;
  run_two_threads(state, [](const Sample& s) { return q.push(s); }, [](Sample& s) { return q.pop(s); });
}

}  // namespace

BENCHMARK(BM_StrataSpscQueue)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_BoostSpscQueue)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_MAIN();

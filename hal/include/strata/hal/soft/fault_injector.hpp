#pragma once
// Faults injected at the bus level of the software HAL, so that real drivers meet them exactly as they
// would meet a bad cable, a noisy bus or an unplugged device. Every decision comes from a seeded Rng,
// so a faulty run repeats bit for bit.
#include <cstdint>

#include "strata/core/random.hpp"
#include "strata/core/static_vector.hpp"
#include "strata/core/time.hpp"

namespace strata::hal::soft {

struct TimeWindow {
  core::Timestamp begin;
  core::Timestamp end;  // exclusive
  bool contains(core::Timestamp t) const { return t >= begin && t < end; }
};

struct FaultPlan {
  double drop_probability = 0.0;     // per byte (serial) or per frame/report/transfer
  double corrupt_probability = 0.0;  // one random bit flipped
  core::Duration extra_latency{};    // added to every delivery
  core::StaticVector<TimeWindow, 8> stalls;   // nothing is delivered inside; deliveries resume after
  core::StaticVector<TimeWindow, 8> unplugs;  // the device is gone inside; traffic is lost
  std::uint64_t seed = 1;
};

struct FaultCounters {
  std::uint64_t dropped = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t stalled = 0;    // deliveries pushed past a stall
  std::uint64_t unplugged = 0;  // operations refused because the device was gone
};

class FaultInjector {
 public:
  FaultInjector() = default;
  explicit FaultInjector(const FaultPlan& plan) : plan_(plan), rng_(plan.seed) {}

  bool active() const {
    return plan_.drop_probability > 0 || plan_.corrupt_probability > 0 || plan_.extra_latency.ns != 0 ||
           !plan_.stalls.empty() || !plan_.unplugs.empty();
  }
  bool unplugged(core::Timestamp now) const {
    for (const TimeWindow& w : plan_.unplugs)
      if (w.contains(now)) return true;
    return false;
  }
  void count_unplugged() { ++counters_.unplugged; }

  // When a unit sent at `t` reaches the host: after the extra latency and after any stall it falls into.
  core::Timestamp delivery_time(core::Timestamp t) {
    core::Timestamp arrival = t + plan_.extra_latency;
    for (const TimeWindow& w : plan_.stalls) {
      if (w.contains(arrival)) {
        arrival = w.end;
        ++counters_.stalled;
      }
    }
    return arrival;
  }
  // Decides one unit's fate; returns false to drop it. May flip one bit in data[0..size).
  bool pass(std::uint8_t* data, std::size_t size) {
    if (plan_.drop_probability > 0 && rng_.bernoulli(plan_.drop_probability)) {
      ++counters_.dropped;
      return false;
    }
    if (size > 0 && plan_.corrupt_probability > 0 && rng_.bernoulli(plan_.corrupt_probability)) {
      data[rng_.below(size)] ^= static_cast<std::uint8_t>(1u << rng_.below(8));
      ++counters_.corrupted;
    }
    return true;
  }

  const FaultCounters& counters() const { return counters_; }
  const FaultPlan& plan() const { return plan_; }

 private:
  FaultPlan plan_;
  core::Rng rng_{1};
  FaultCounters counters_;
};

}  // namespace strata::hal::soft

#include "strata/core/clock_domain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "strata/core/random.hpp"

namespace strata::core {
namespace {

using namespace literals;

// A device whose µs counter runs at (1 - drift) of host speed, sampled at 200 Hz (a D435i IMU), with
// a random USB transport delay of 0.2..3 ms on top of a fixed 0.5 ms.
struct SimulatedDevice {
  double drift_ppm = 0.0;
  std::uint64_t counter_start_us = 0;
  Timestamp host_start = Timestamp::from_seconds(1000.0);
  Rng rng{7};

  std::uint64_t counter_at(Timestamp true_host) const {
    const double elapsed_us = static_cast<double>((true_host - host_start).ns) * 1e-3 * (1.0 - drift_ppm * 1e-6);
    return counter_start_us + static_cast<std::uint64_t>(std::llround(elapsed_us));
  }
  Timestamp arrival(Timestamp true_host) {
    return true_host + 500_us + Duration::from_seconds(rng.uniform(0.0002, 0.003));
  }
};

TEST(ClockDomain, FollowsDriftAndStaysNearTrueTime) {
  SimulatedDevice dev;
  dev.drift_ppm = 80.0;
  ClockDomainTranslator tr;
  double worst_error_us = 0.0;
  for (int i = 0; i < 200 * 60; ++i) {  // one minute
    const Timestamp truth = dev.host_start + 5_ms * i;
    const TranslatedTime t = tr.translate(dev.counter_at(truth), dev.arrival(truth));
    EXPECT_FALSE(t.jumped);
    if (i > 200 * 20) {  // after 20 s of convergence
      // The envelope can only find truth + the smallest transport delay (0.5 ms + ~0.2 ms).
      const double error_us = std::fabs(static_cast<double>((t.host - (truth + 500_us)).ns) * 1e-3);
      worst_error_us = std::max(worst_error_us, error_us);
    }
  }
  EXPECT_LT(worst_error_us, 300.0);
  EXPECT_NEAR(tr.drift_ppm(), 80.0, 15.0);
  EXPECT_EQ(tr.jumps(), 0u);
}

TEST(ClockDomain, UnwrapsA32BitMicrosecondCounter) {
  SimulatedDevice dev;
  dev.counter_start_us = 0xFFFFFFFFull - 2'000'000;  // wraps two seconds in
  ClockDomainTranslator tr;                          // default: 32-bit µs counter
  Timestamp previous{};
  int wraps_flagged = 0;
  for (int i = 0; i < 200 * 5; ++i) {
    const Timestamp truth = dev.host_start + 5_ms * i;
    const std::uint64_t raw = dev.counter_at(truth) & 0xFFFFFFFFull;
    const TranslatedTime t = tr.translate(raw, dev.arrival(truth));
    if (t.wrapped) ++wraps_flagged;
    EXPECT_FALSE(t.jumped) << "sample " << i;
    if (i > 0) {
      EXPECT_GE(t.host, previous);
      EXPECT_LT((t.host - previous).ns, (10_ms).ns);  // no 71-minute leap at the wrap
    }
    previous = t.host;
  }
  EXPECT_EQ(wraps_flagged, 1);
  EXPECT_EQ(tr.wraps(), 1u);
}

TEST(ClockDomain, DetectsAForwardJumpAndReanchors) {
  SimulatedDevice dev;
  ClockDomainTranslator tr;
  Timestamp previous{};
  for (int i = 0; i < 400; ++i) {
    const Timestamp truth = dev.host_start + 5_ms * i;
    std::uint64_t raw = dev.counter_at(truth);
    if (i >= 200) raw += 3'000'000;  // the device counter leaps 3 s ahead
    const TranslatedTime t = tr.translate(raw, dev.arrival(truth));
    EXPECT_EQ(t.jumped, i == 200) << "sample " << i;
    if (i > 0) {
      EXPECT_GE(t.host, previous);
      EXPECT_LT((t.host - previous).ns, (10_ms).ns);  // the 3 s leap does not reach the output
    }
    previous = t.host;
  }
  EXPECT_EQ(tr.jumps(), 1u);
}

TEST(ClockDomain, BackwardStepIsAJumpAndOutputStaysMonotonic) {
  SimulatedDevice dev;
  ClockDomainTranslator tr;
  Timestamp previous{};
  for (int i = 0; i < 300; ++i) {
    const Timestamp truth = dev.host_start + 5_ms * i;
    std::uint64_t raw = dev.counter_at(truth) + 10'000'000;
    if (i >= 150) raw -= 2'000'000;  // device clock reset 2 s backwards
    const TranslatedTime t = tr.translate(raw, dev.arrival(truth));
    EXPECT_EQ(t.jumped, i == 150);
    if (i > 0) {
      EXPECT_GE(t.host, previous);
    }
    previous = t.host;
  }
  EXPECT_EQ(tr.jumps(), 1u);
}

TEST(ClockDomain, RepeatedTimestampsFlaggedNotAdvanced) {
  ClockDomainTranslator tr;
  const Timestamp base = Timestamp::from_seconds(5.0);
  const TranslatedTime a = tr.translate(1000, base);
  const TranslatedTime b = tr.translate(1000, base + 1_ms);
  EXPECT_FALSE(a.repeated);
  EXPECT_TRUE(b.repeated);
  EXPECT_EQ(b.host, a.host);
  EXPECT_EQ(tr.repeats(), 1u);
}

TEST(ClockDomain, NeverStampsAfterArrival) {
  SimulatedDevice dev;
  dev.drift_ppm = -150.0;  // device runs fast
  ClockDomainTranslator tr;
  for (int i = 0; i < 200 * 30; ++i) {
    const Timestamp truth = dev.host_start + 5_ms * i;
    const Timestamp arrival = dev.arrival(truth);
    const TranslatedTime t = tr.translate(dev.counter_at(truth), arrival);
    ASSERT_LE(t.host, arrival);
  }
  EXPECT_NEAR(tr.drift_ppm(), -150.0, 20.0);
}

}  // namespace
}  // namespace strata::core

#include "strata/hal/soft/soft_gpio_line.hpp"

#include <gtest/gtest.h>

namespace strata::hal::soft {
namespace {

using namespace core::literals;

// A data-ready pin that pulses every 500 µs (a 2 kHz IMU): rising edge, falling 50 µs later.
class DrdyPin final : public GpioEmulator {
 public:
  void produce_edges(core::Timestamp now, GpioEdgeSink& sink) override {
    for (;;) {
      const bool rising = !high_;
      const core::Timestamp t = rising ? next_ : next_ + 50_us;
      if (t > now) return;
      sink.edge(rising, t);
      high_ = rising;
      if (!rising) next_ += 500_us;
    }
  }
  bool high_ = false;
  bool level(core::Timestamp now) const override { return (now.ns % 500'000) < 50'000; }
  core::Timestamp next_ = core::Timestamp{} + 500_us;
};

TEST(SoftGpioLine, DeliversRisingEdgesWithTheirTimes) {
  core::SimulatedClock clock;
  DrdyPin pin;
  SoftGpioLine line("soft:gpiochip0:17", clock, pin, GpioEdgeKind::rising);
  clock.advance_to(core::Timestamp{} + 2_ms);
  GpioEdge e;
  int edges = 0;
  while (line.wait_edge(e, 0_ms).value()) {
    EXPECT_TRUE(e.rising);
    EXPECT_EQ(e.time.ns, 500'000LL * (edges + 1));
    ++edges;
  }
  EXPECT_EQ(edges, 4);
}

TEST(SoftGpioLine, SlowReaderLosesOldEdgesAndItIsCounted) {
  core::SimulatedClock clock;
  DrdyPin pin;
  SoftGpioLine line("soft:gpio", clock, pin, GpioEdgeKind::both);
  clock.advance_to(core::Timestamp{} + 10_ms);  // 20 rising + 19 falling edges, the kernel keeps 16
  GpioEdge e;
  int edges = 0;
  while (line.wait_edge(e, 0_ms).value()) ++edges;
  EXPECT_EQ(edges, 16);
  EXPECT_EQ(line.overflowed_edges(), 23u);
}

TEST(SoftGpioLine, DroppedInterruptsAreMissing) {
  core::SimulatedClock clock;
  DrdyPin pin;
  FaultPlan plan;
  plan.drop_probability = 0.2;
  SoftGpioLine line("soft:gpio", clock, pin, GpioEdgeKind::rising, plan);
  int edges = 0;
  GpioEdge e;
  for (int ms = 1; ms <= 1000; ++ms) {
    clock.advance_to(core::Timestamp{} + core::Duration::milliseconds(ms));
    while (line.wait_edge(e, 0_ms).value()) ++edges;
  }
  EXPECT_NEAR(edges, 1600, 80);
  EXPECT_EQ(static_cast<std::uint64_t>(edges) + line.fault_counters().dropped, 2000u);
}

}  // namespace
}  // namespace strata::hal::soft

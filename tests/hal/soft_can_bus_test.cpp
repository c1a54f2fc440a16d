#include "strata/hal/soft/soft_can_bus.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace strata::hal::soft {
namespace {

using namespace core::literals;

class PeriodicNode final : public CanNodeEmulator {
 public:
  PeriodicNode(std::uint32_t id, core::Duration period, core::Duration phase) : id_(id), period_(period), next_(core::Timestamp{} + phase) {}
  void on_frame(const CanFrame& frame, core::Timestamp) override { heard.push_back(frame.id); }
  void produce_frames(core::Timestamp now, CanFrameSink& bus) override {
    while (next_ <= now) {
      CanFrame f;
      f.id = id_;
      f.dlc = 8;
      f.data[0] = counter_++;
      bus.transmit(f, next_);
      next_ += period_;
    }
  }
  std::vector<std::uint32_t> heard;

 private:
  std::uint32_t id_;
  core::Duration period_;
  core::Timestamp next_;
  std::uint8_t counter_ = 0;
};

TEST(SoftCanBus, FramesFromSeveralNodesArriveInTimeOrder) {
  core::SimulatedClock clock;
  SoftCanBus bus("soft:can0", clock);
  PeriodicNode a(0x100, 10_ms, 0_ms), b(0x200, 10_ms, 5_ms);
  ASSERT_TRUE(bus.attach(a).ok());
  ASSERT_TRUE(bus.attach(b).ok());
  clock.advance_to(core::Timestamp{} + 50_ms + 500_us);  // the frame sent at 50 ms has arrived
  CanFrame f;
  std::vector<std::uint32_t> ids;
  core::Timestamp previous{};
  while (bus.receive(f, 0_ms).value()) {
    EXPECT_GE(f.time, previous);
    previous = f.time;
    ids.push_back(f.id);
  }
  ASSERT_EQ(ids.size(), 11u);  // a at 0,10,..,50 (6), b at 5,..,45 (5)
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], i % 2 == 0 ? 0x100u : 0x200u);
}

TEST(SoftCanBus, FiltersAndHostFramesReachNodes) {
  core::SimulatedClock clock;
  SoftCanBus bus("soft:can0", clock);
  PeriodicNode a(0x100, 1_ms, 0_ms), b(0x201, 1_ms, 0_ms);
  ASSERT_TRUE(bus.attach(a).ok());
  ASSERT_TRUE(bus.attach(b).ok());
  const CanFilter only_0x2xx{0x200, 0xF00, true};
  ASSERT_TRUE(bus.set_filters(std::span<const CanFilter>(&only_0x2xx, 1)).ok());
  CanFrame cmd;
  cmd.id = 0x55;
  cmd.dlc = 2;
  ASSERT_TRUE(bus.send(cmd).ok());
  EXPECT_EQ(a.heard.size(), 1u);
  EXPECT_EQ(b.heard.size(), 1u);
  clock.advance_to(core::Timestamp{} + 10_ms + 500_us);
  CanFrame f;
  int received = 0;
  while (bus.receive(f, 0_ms).value()) {
    EXPECT_EQ(f.id, 0x201u);
    ++received;
  }
  EXPECT_EQ(received, 11);
  EXPECT_EQ(bus.counters().filtered_out, 11u);
}

class BurstNode final : public CanNodeEmulator {
 public:
  void on_frame(const CanFrame&, core::Timestamp) override {}
  void produce_frames(core::Timestamp, CanFrameSink& bus) override {
    for (; sent_ < 20; ++sent_) {
      CanFrame f;
      f.id = 0x1;
      f.dlc = 8;
      bus.transmit(f, core::Timestamp{});  // all queued at t = 0
    }
  }

 private:
  int sent_ = 0;
};

TEST(SoftCanBus, FramesArePacedAtTheBitRate) {
  core::SimulatedClock clock;
  SoftCanBus bus("soft:can0", clock, 125000);
  BurstNode burst;
  ASSERT_TRUE(bus.attach(burst).ok());
  CanFrame f;
  EXPECT_FALSE(bus.receive(f, 0_ms).value());  // the first frame is still on the wire
  clock.advance_to(core::Timestamp{} + 30_ms);
  core::Timestamp first{}, last{};
  int n = 0;
  while (bus.receive(f, 0_ms).value()) {
    if (n == 0) first = f.time;
    last = f.time;
    ++n;
  }
  ASSERT_EQ(n, 20);
  // 29-bit id, 8 bytes: 131 bits + stuffing = 157 bits = 1.256 ms at 125 kbit/s.
  EXPECT_NEAR(static_cast<double>((last - first).ns) / (n - 1), 1.256e6, 1e3);
}

}  // namespace
}  // namespace strata::hal::soft

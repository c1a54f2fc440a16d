#include "strata/hal/soft/soft_serial_port.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "strata/core/alloc_guard.hpp"

namespace strata::hal::soft {
namespace {

using namespace core::literals;

// A device that streams a counting byte pattern at full line speed once DTR is released, and echoes
// what the host sends.
class CountingDevice final : public SerialEmulator {
 public:
  explicit CountingDevice(std::uint32_t baud) : baud_(baud) {}
  std::uint32_t device_baud() const override { return baud_; }
  void on_host_bytes(std::span<const std::uint8_t> bytes, core::Timestamp now) override {
    echo_.assign(bytes.begin(), bytes.end());
    echo_time_ = now;
  }
  void on_modem_lines(bool dtr, bool, core::Timestamp now) override {
    streaming_ = !dtr;
    if (streaming_) next_ = now;
  }
  void produce(core::Timestamp now, SerialTxSink& line) override {
    if (!echo_.empty()) {
      line.send(echo_, echo_time_);
      echo_.clear();
    }
    // One byte per byte-time while streaming.
    const core::Duration per_byte = core::Duration::nanoseconds(10'000'000'000LL / baud_);
    while (streaming_ && next_ <= now) {
      const std::uint8_t b = counter_++;
      line.send(std::span<const std::uint8_t>(&b, 1), next_);
      next_ += per_byte;
    }
  }

 private:
  std::uint32_t baud_;
  std::vector<std::uint8_t> echo_;
  core::Timestamp echo_time_{};
  bool streaming_ = false;
  core::Timestamp next_{};
  std::uint8_t counter_ = 0;
};

TEST(SoftSerialPort, BytesTravelAtLineSpeed) {
  core::SimulatedClock clock;
  CountingDevice device(115200);
  SoftSerialPort port("soft:lidar", clock, device, 115200);
  const std::array<std::uint8_t, 2> request{0xA5, 0x50};
  ASSERT_TRUE(port.write(request).ok());
  std::array<std::uint8_t, 16> buf{};
  // 115200 baud: 86.8 µs per byte, so after 100 µs only the first echoed byte has arrived.
  clock.advance_to(clock.now() + 100_us);
  auto n = port.read(buf, 0_ms);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value(), 1u);
  EXPECT_EQ(buf[0], 0xA5);
  clock.advance_to(clock.now() + 100_us);
  n = port.read(buf, 0_ms);
  ASSERT_EQ(n.value(), 1u);
  EXPECT_EQ(buf[0], 0x50);
}

TEST(SoftSerialPort, StreamRateMatchesBaud) {
  core::SimulatedClock clock;
  CountingDevice device(256000);
  SoftSerialPort port("soft:lidar", clock, device, 256000);
  ASSERT_TRUE(port.set_dtr(false).ok());
  std::array<std::uint8_t, 4096> buf{};
  std::size_t total = 0;
  std::uint8_t expected = 0;
  bool in_order = true;
  for (int ms = 1; ms <= 1000; ++ms) {
    clock.advance_to(core::Timestamp{} + core::Duration::milliseconds(ms));
    const auto n = port.read(buf, 0_ms);
    ASSERT_TRUE(n.ok());
    for (std::size_t i = 0; i < n.value(); ++i) in_order &= buf[i] == expected++;
    total += n.value();
  }
  EXPECT_TRUE(in_order);
  EXPECT_NEAR(static_cast<double>(total), 25600.0, 2.0);  // 256000 baud / 10 bits per byte
  EXPECT_EQ(port.counters().rx_overflow, 0u);
}

TEST(SoftSerialPort, SlowReaderOverflowsTheReceiveBufferAndItIsCounted) {
  core::SimulatedClock clock;
  CountingDevice device(115200);
  SoftSerialPort port("soft:lidar", clock, device, 115200, /*rx_capacity_bytes=*/1024);
  ASSERT_TRUE(port.set_dtr(false).ok());
  clock.advance_to(clock.now() + 1_s);  // 11520 bytes arrive, only 1024 fit
  std::array<std::uint8_t, 4096> buf{};
  const auto n = port.read(buf, 0_ms);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value(), 1024u);
  EXPECT_NEAR(static_cast<double>(port.counters().rx_overflow), 11520.0 - 1024.0, 2.0);
  EXPECT_EQ(buf[0], 0);  // the oldest bytes were kept, later arrivals lost
  EXPECT_EQ(buf[1023], static_cast<std::uint8_t>(1023 & 0xFF));
}

TEST(SoftSerialPort, WrongBaudGivesGarbage) {
  core::SimulatedClock clock;
  CountingDevice device(256000);
  SoftSerialPort port("soft:lidar", clock, device, 115200);
  ASSERT_TRUE(port.set_dtr(false).ok());
  clock.advance_to(clock.now() + 10_ms);
  std::array<std::uint8_t, 512> buf{};
  const auto n = port.read(buf, 0_ms);
  ASSERT_GT(n.value(), 10u);
  int matches = 0;
  for (std::size_t i = 0; i < n.value(); ++i) matches += buf[i] == static_cast<std::uint8_t>(i);
  EXPECT_LT(matches, 10);
  EXPECT_GT(port.counters().garbled, 0u);
  ASSERT_TRUE(port.set_baud(256000).ok());  // after switching, bytes are clean again
  ASSERT_TRUE(port.flush_input().ok());
  clock.advance_to(clock.now() + 10_ms);
  const auto m = port.read(buf, 0_ms);
  ASSERT_GT(m.value(), 6u);
  // The byte that was on the wire at the switch is still garbage; the ones after it count up again.
  EXPECT_EQ(static_cast<std::uint8_t>(buf[5] - buf[4]), 1);
}

TEST(SoftSerialPort, FaultsDropCorruptStallAndUnplug) {
  core::SimulatedClock clock;
  CountingDevice device(115200);
  FaultPlan plan;
  plan.drop_probability = 0.01;
  plan.corrupt_probability = 0.01;
  plan.seed = 99;
  ASSERT_TRUE(plan.stalls.push_back(TimeWindow{core::Timestamp{} + 200_ms, core::Timestamp{} + 300_ms}));
  ASSERT_TRUE(plan.unplugs.push_back(TimeWindow{core::Timestamp{} + 600_ms, core::Timestamp{} + 700_ms}));
  SoftSerialPort port("soft:lidar", clock, device, 115200, 65536, plan);
  ASSERT_TRUE(port.set_dtr(false).ok());
  std::array<std::uint8_t, 8192> buf{};
  std::size_t during_stall = 0;
  int gone_reads = 0;
  for (int ms = 1; ms <= 1000; ++ms) {
    clock.advance_to(core::Timestamp{} + core::Duration::milliseconds(ms));
    const auto n = port.read(buf, 0_ms);
    if (!n.ok()) {
      EXPECT_EQ(n.error().code(), core::ErrorCode::device_gone);
      ++gone_reads;
      continue;
    }
    if (ms > 201 && ms < 300) during_stall += n.value();
  }
  EXPECT_EQ(during_stall, 0u);
  EXPECT_EQ(gone_reads, 100);
  const FaultCounters& f = port.fault_counters();
  EXPECT_NEAR(static_cast<double>(f.dropped), 115.0, 50.0);  // ~1 % of ~11500 bytes
  EXPECT_GT(f.corrupted, 50u);
  EXPECT_GT(f.stalled, 1000u);
  EXPECT_GT(f.unplugged, 1000u);
}

TEST(SoftSerialPort, SameFaultSeedSameBytes) {
  auto run = [] {
    core::SimulatedClock clock;
    CountingDevice device(115200);
    FaultPlan plan;
    plan.corrupt_probability = 0.05;
    plan.drop_probability = 0.05;
    plan.seed = 5;
    SoftSerialPort port("soft:x", clock, device, 115200, 65536, plan);
    (void)port.set_dtr(false);
    std::vector<std::uint8_t> all;
    std::array<std::uint8_t, 1024> buf{};
    for (int ms = 1; ms <= 200; ++ms) {
      clock.advance_to(core::Timestamp{} + core::Duration::milliseconds(ms));
      const auto n = port.read(buf, 0_ms);
      all.insert(all.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n.value()));
    }
    return all;
  };
  EXPECT_EQ(run(), run());
}

TEST(SoftSerialPort, SteadyStateReadsDoNotAllocate) {
  core::SimulatedClock clock;
  CountingDevice device(115200);
  SoftSerialPort port("soft:lidar", clock, device, 115200);
  ASSERT_TRUE(port.set_dtr(false).ok());
  std::array<std::uint8_t, 1024> buf{};
  core::ScopedAllocationFreeze freeze;
  for (int ms = 1; ms <= 10000; ++ms) {
    clock.advance_to(core::Timestamp{} + core::Duration::milliseconds(ms));
    (void)port.read(buf, 0_ms);
  }
  EXPECT_EQ(freeze.allocations(), 0u);
}

}  // namespace
}  // namespace strata::hal::soft

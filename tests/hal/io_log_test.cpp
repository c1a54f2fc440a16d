// The device log (hal/io_log): the replay queue, recording taps and replay devices. The taps and
// replay devices meet here through a scripted feed, so each rule of replay is tested on its own: data
// is handed over when due, transactions in order and checked, the end of the log is device_gone.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "strata/core/alloc_guard.hpp"
#include "strata/core/clock.hpp"
#include "strata/hal/io_log/replay_devices.hpp"
#include "strata/hal/io_log/tap_devices.hpp"
#include "strata/hal/soft/soft_serial_port.hpp"

namespace strata::hal::io_log {
namespace {

using core::Duration;
using core::Timestamp;

Timestamp ms(std::int64_t v) { return Timestamp{v * 1'000'000}; }

// Owns copies of events and hands them to a channel as a log feed would.
class ScriptFeed final : public IoFeed {
 public:
  void add(Timestamp t, IoCall call, std::uint32_t tag, std::int32_t result, std::vector<std::uint8_t> request,
           std::vector<std::uint8_t> response) {
    events_.push_back({t, call, tag, result, std::move(request), std::move(response)});
  }
  void route_to(ReplayChannel& channel) { channel_ = &channel; }
  void fill_until(Timestamp t) override {
    while (fill_next(t)) {
    }
  }
  bool fill_next(Timestamp limit) override {
    if (next_ == events_.size() || events_[next_].time > limit) return false;
    const Stored& e = events_[next_++];
    channel_->deliver(IoEvent{e.time, e.call, e.tag, e.result, e.request, e.response});
    return true;
  }

 private:
  struct Stored {
    Timestamp time;
    IoCall call;
    std::uint32_t tag;
    std::int32_t result;
    std::vector<std::uint8_t> request, response;
  };
  std::vector<Stored> events_;
  std::size_t next_ = 0;
  ReplayChannel* channel_ = nullptr;
};

TEST(IoQueue, KeepsVariableSizeEventsInOrderAcrossTheWrapAndRefusesWhenFull) {
  IoQueue q;
  ASSERT_TRUE(q.init(4096, "test").ok());
  std::vector<std::uint8_t> bytes(700);
  core::AllocationGuard::freeze();
  std::uint32_t pushed = 0, popped = 0;
  for (int round = 0; round < 500; ++round) {
    // Sizes vary so that records land across the ring's end in every way.
    const std::size_t n = static_cast<std::size_t>((round * 37) % 700);
    for (std::size_t i = 0; i < n; ++i) bytes[i] = static_cast<std::uint8_t>(pushed + i);
    if (q.push(IoEvent{ms(pushed), IoCall::serial_read, pushed, static_cast<std::int32_t>(n), {}, {bytes.data(), n}})) ++pushed;
    if (round % 3 != 0 && !q.empty()) {
      const IoEvent& e = q.front();
      ASSERT_EQ(e.tag, popped);
      ASSERT_EQ(e.time, ms(popped));
      ASSERT_EQ(e.response.size(), static_cast<std::size_t>(e.result));
      for (std::size_t i = 0; i < e.response.size(); ++i) ASSERT_EQ(e.response[i], static_cast<std::uint8_t>(popped + i));
      q.pop();
      ++popped;
    }
  }
  core::AllocationGuard::thaw();
  EXPECT_EQ(core::AllocationGuard::allocations_since_freeze(), 0u);
  EXPECT_GT(q.overflows(), 0u);  // it filled up: pushes outnumber pops two to one
  EXPECT_GT(pushed, 100u);
  std::vector<std::uint8_t> too_big(5000);
  EXPECT_FALSE(q.push(IoEvent{ms(0), IoCall::serial_read, 0, 0, {}, too_big}));
}

class ReplaySerial : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(channel_.init(1 << 16, 1 << 16).ok());
    feed_.route_to(channel_);
  }
  core::SimulatedClock clock_;
  ScriptFeed feed_;
  ReplayChannel channel_{"replay:test", clock_, feed_};
  ReplaySerialPort port_{channel_};
};

TEST_F(ReplaySerial, HandsBytesOverWhenTheyAreDueAndJoinsReads) {
  feed_.add(ms(10), IoCall::serial_read, 0, 3, {}, {1, 2, 3});
  feed_.add(ms(20), IoCall::serial_read, 0, 2, {}, {4, 5});
  std::uint8_t buf[4]{};
  clock_.advance_to(ms(5));
  EXPECT_EQ(port_.read(buf, Duration{}).value(), 0u);  // nothing due yet
  clock_.advance_to(ms(20));
  ASSERT_EQ(port_.read(buf, Duration{}).value(), 4u);  // both reads, cut to the buffer
  EXPECT_EQ((std::vector<std::uint8_t>(buf, buf + 4)), (std::vector<std::uint8_t>{1, 2, 3, 4}));
  ASSERT_EQ(port_.read(buf, Duration{}).value(), 1u);
  EXPECT_EQ(buf[0], 5);
}

TEST_F(ReplaySerial, ALoggedErrorComesBackAtItsTime) {
  feed_.add(ms(10), IoCall::serial_read, 0, 1, {}, {9});
  feed_.add(ms(11), IoCall::serial_read, 0, encode_error(core::ErrorCode::device_gone), {}, {});
  std::uint8_t buf[8]{};
  clock_.advance_to(ms(12));
  EXPECT_EQ(port_.read(buf, Duration{}).value(), 1u);  // the byte first
  const auto r = port_.read(buf, Duration{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code(), core::ErrorCode::device_gone);
}

TEST_F(ReplaySerial, WritesAreCheckedAgainstTheLog) {
  feed_.add(ms(1), IoCall::serial_write, 0, 2, {0xA5, 0x20}, {});
  feed_.add(ms(2), IoCall::serial_write, 0, 2, {0xA5, 0x25}, {});
  const std::uint8_t scan[] = {0xA5, 0x20}, other[] = {0xA5, 0x50};
  EXPECT_EQ(port_.write(scan).value(), 2u);
  EXPECT_EQ(channel_.counters().divergences, 0u);
  EXPECT_FALSE(port_.write(other).ok());
  EXPECT_EQ(channel_.counters().divergences, 1u);
  const auto end = port_.write(scan);  // the log has no more writes
  ASSERT_FALSE(end.ok());
  EXPECT_EQ(end.error().code(), core::ErrorCode::device_gone);
  EXPECT_EQ(channel_.counters().log_exhausted, 1u);
}

TEST(ReplayBus, AnswersTransfersInOrderWhateverTheTime) {
  core::SimulatedClock clock;
  ScriptFeed feed;
  ReplayChannel channel("replay:bus", clock, feed);
  ASSERT_TRUE(channel.init(4096, 4096).ok());
  feed.route_to(channel);
  feed.add(ms(100), IoCall::bus_transfer, 1, 0, {0x80}, {0xFA});             // chip id
  feed.add(ms(101), IoCall::bus_transfer, 2, 0, {0x82}, {0x10, 0x20});       // a burst
  feed.add(ms(102), IoCall::bus_transfer, 1, encode_error(core::ErrorCode::io_error), {0x80}, {});
  ReplayBusDevice bus(channel, 0x80);
  // Asked before the logged time (replay's schedule need not be the recording's): still answered.
  EXPECT_EQ(bus.read_register(0x00).value(), 0xFA);
  std::uint8_t two[2]{};
  ASSERT_TRUE(bus.read_registers(0x02, two).ok());
  EXPECT_EQ(two[1], 0x20);
  EXPECT_EQ(bus.read_register(0x00).error().code(), core::ErrorCode::io_error);  // the logged failure
  EXPECT_EQ(channel.counters().transactions, 3u);
  // An answer logged much later than now is not read ahead for (a call the log never answered
  // must not drain it): the device reports itself gone.
  feed.add(ms(5000), IoCall::bus_transfer, 1, 0, {0x80}, {0xFA});
  EXPECT_EQ(bus.read_register(0x00).error().code(), core::ErrorCode::device_gone);
  EXPECT_EQ(channel.counters().log_exhausted, 1u);
  clock.advance_to(ms(4500));
  EXPECT_EQ(bus.read_register(0x00).value(), 0xFA);
}

// A device that answers each host byte with its complement, to tap a real soft port.
class Complement final : public soft::SerialEmulator {
 public:
  std::uint32_t device_baud() const override { return 115200; }
  void on_host_bytes(std::span<const std::uint8_t> bytes, Timestamp now) override {
    for (std::uint8_t b : bytes) pending_.push_back(static_cast<std::uint8_t>(~b));
    at_ = now;
  }
  void on_modem_lines(bool, bool, Timestamp) override {}
  void produce(Timestamp, soft::SerialTxSink& line) override {
    if (!pending_.empty()) line.send(pending_, at_);
    pending_.clear();
  }

 private:
  std::vector<std::uint8_t> pending_;
  Timestamp at_{};
};

struct CollectingSink final : IoSink {
  void on_io(const IoEvent& e) override {
    events.push_back(e.call);
    bytes.insert(bytes.end(), e.response.begin(), e.response.end());
    sizes.push_back(e.request.size() + e.response.size());
  }
  std::size_t max_payload_bytes() const override { return 4; }
  std::vector<IoCall> events;
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> sizes;
};

TEST(TapSerial, LogsWritesAndReadsAndSplitsReadsToFitTheSink) {
  core::SimulatedClock clock;
  Complement device;
  soft::SoftSerialPort soft("sim:tap", clock, device, 115200);
  CollectingSink sink;
  TapSerialPort tap(soft, clock, sink);
  const std::uint8_t out[] = {1, 2, 3, 4, 5, 6};
  ASSERT_EQ(tap.write(out).value(), 6u);
  clock.advance_to(ms(10));
  std::uint8_t in[16]{};
  ASSERT_EQ(tap.read(in, Duration{}).value(), 6u);
  EXPECT_EQ(tap.read(in, Duration{}).value(), 0u);  // an empty read is not logged
  EXPECT_EQ(sink.events, (std::vector<IoCall>{IoCall::serial_write, IoCall::serial_read, IoCall::serial_read}));
  EXPECT_EQ(sink.bytes, (std::vector<std::uint8_t>{0xFE, 0xFD, 0xFC, 0xFB, 0xFA, 0xF9}));
  EXPECT_EQ(sink.sizes, (std::vector<std::size_t>{6, 4, 2}));
}

TEST(IoCallNames, EveryCallHasAName) {
  for (std::uint8_t c = 1; is_known(c); ++c) EXPECT_STRNE(to_string(static_cast<IoCall>(c)), "unknown call");
  EXPECT_FALSE(is_known(0));
  EXPECT_FALSE(is_known(200));
  EXPECT_EQ(decode_status(-200).code(), core::ErrorCode::corrupt_data);
  EXPECT_EQ(decode_status(std::numeric_limits<std::int32_t>::min()).code(), core::ErrorCode::corrupt_data);
  EXPECT_EQ(decode_status(encode_error(core::ErrorCode::timeout)).code(), core::ErrorCode::timeout);
}

}  // namespace
}  // namespace strata::hal::io_log

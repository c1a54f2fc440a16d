// The A2 emulator seen from the host side of the line, byte by byte (no driver code involved).
#include "strata/sim/rplidar_emulator.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "strata/core/clock.hpp"

namespace strata::sim {
namespace {

using Bytes = std::vector<std::uint8_t>;
using core::Duration;

class Line {
 public:
  explicit Line(const RplidarEmulatorConfig& c = {})
      : emulator(c), port("sim", clock, emulator, emulator.device_baud(), 1 << 16) {}
  Bytes exchange(const Bytes& request, Duration wait = Duration::milliseconds(20)) {
    (void)port.write(request);
    return read_after(wait);
  }
  Bytes read_after(Duration wait) {
    (void)clock.advance_to(clock.now() + wait);
    Bytes out(1 << 16);
    const auto n = port.read(out, Duration{});
    out.resize(n.ok() ? n.value() : 0);
    return out;
  }
  core::SimulatedClock clock;
  RplidarEmulator emulator;
  hal::soft::SoftSerialPort port;
};

Bytes head(const Bytes& b, std::size_t n) { return Bytes(b.begin(), b.begin() + static_cast<long>(std::min(n, b.size()))); }

TEST(RplidarEmulator, Baud) {
  EXPECT_EQ(RplidarEmulator(RplidarEmulatorConfig{}).device_baud(), 115200u);
  RplidarEmulatorConfig c;
  c.model = RplidarModel::a2m12;
  EXPECT_EQ(RplidarEmulator(c).device_baud(), 256000u);
}

TEST(RplidarEmulator, AnswersInfoHealthSampleRateAndBoardFlag) {
  Line l;
  const Bytes info = l.exchange({0xA5, 0x50});
  ASSERT_EQ(info.size(), 27u);
  EXPECT_EQ(head(info, 11), (Bytes{0xA5, 0x5A, 0x14, 0, 0, 0, 0x04, 0x28, 0x1D, 0x01, 0x05}));
  EXPECT_EQ(l.exchange({0xA5, 0x52}), (Bytes{0xA5, 0x5A, 0x03, 0, 0, 0, 0x06, 0, 0, 0}));
  l.emulator.set_health(1, 0x0102);
  EXPECT_EQ(l.exchange({0xA5, 0x52}), (Bytes{0xA5, 0x5A, 0x03, 0, 0, 0, 0x06, 1, 0x02, 0x01}));
  EXPECT_EQ(l.exchange({0xA5, 0x59}), (Bytes{0xA5, 0x5A, 0x04, 0, 0, 0, 0x15, 0xF4, 0x01, 0xFA, 0x00}));
  EXPECT_EQ(l.exchange({0xA5, 0xFF, 0x04, 0, 0, 0, 0, 0x5E}), (Bytes{0xA5, 0x5A, 0x04, 0, 0, 0, 0xFF, 0, 0, 0, 0}));
  // A request with a wrong checksum is ignored.
  EXPECT_TRUE(l.exchange({0xA5, 0xFF, 0x04, 0, 0, 0, 0, 0x5F}).empty());
  EXPECT_EQ(l.emulator.counters().bad_requests, 1u);
}

TEST(RplidarEmulator, AnswersLidarConf) {
  Line l;
  EXPECT_EQ(l.exchange({0xA5, 0x84, 0x04, 0x70, 0, 0, 0, 0xA5 ^ 0x84 ^ 0x04 ^ 0x70}),
            (Bytes{0xA5, 0x5A, 0x06, 0, 0, 0, 0x20, 0x70, 0, 0, 0, 0x02, 0x00}));
  EXPECT_EQ(l.exchange({0xA5, 0x84, 0x04, 0x7C, 0, 0, 0, 0x59}),
            (Bytes{0xA5, 0x5A, 0x06, 0, 0, 0, 0x20, 0x7C, 0, 0, 0, 0x01, 0x00}));
  EXPECT_EQ(l.exchange({0xA5, 0x84, 0x06, 0x71, 0, 0, 0, 0, 0, 0x56}),
            (Bytes{0xA5, 0x5A, 0x08, 0, 0, 0, 0x20, 0x71, 0, 0, 0, 0x00, 0xF4, 0x01, 0x00}));  // 500 µs Q8
  EXPECT_EQ(l.exchange({0xA5, 0x84, 0x06, 0x74, 0, 0, 0, 1, 0, 0xA5 ^ 0x84 ^ 0x06 ^ 0x74 ^ 1}),
            (Bytes{0xA5, 0x5A, 0x08, 0, 0, 0, 0x20, 0x74, 0, 0, 0, 0x00, 0x0C, 0x00, 0x00}));  // 12 m Q8
  EXPECT_EQ(l.exchange({0xA5, 0x84, 0x06, 0x75, 0, 0, 0, 1, 0, 0xA5 ^ 0x84 ^ 0x06 ^ 0x75 ^ 1}),
            (Bytes{0xA5, 0x5A, 0x05, 0, 0, 0, 0x20, 0x75, 0, 0, 0, 0x82}));
  EXPECT_EQ(l.exchange({0xA5, 0x84, 0x06, 0x7F, 0, 0, 0, 0, 0, 0xA5 ^ 0x84 ^ 0x06 ^ 0x7F}),
            (Bytes{0xA5, 0x5A, 0x0D, 0, 0, 0, 0x20, 0x7F, 0, 0, 0, 'S', 't', 'a', 'n', 'd', 'a', 'r', 'd', 0}));
}

TEST(RplidarEmulator, ScanStartsAfterSpinUpWithValidNodes) {
  Line l;
  l.port.set_dtr(false).ok();  // motor on at t = 0
  const Bytes start = l.exchange({0xA5, 0x20}, Duration::milliseconds(500));
  EXPECT_EQ(start, (Bytes{0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81}));  // still spinning up: no nodes
  const Bytes nodes = l.read_after(Duration::milliseconds(1300));  // t = 1.8 s: 1.1 s of samples
  ASSERT_NEAR(static_cast<double>(nodes.size()) / 5.0, 2200.0, 5.0);
  int starts = 0;
  for (std::size_t i = 0; i + 5 <= nodes.size(); i += 5) {
    const std::uint8_t b0 = nodes[i];
    EXPECT_EQ(((b0 >> 1) ^ b0) & 1, 1);
    EXPECT_EQ(nodes[i + 1] & 1, 1);
    starts += b0 & 1;
  }
  EXPECT_EQ(starts, 11);  // one per revolution at 10 Hz
  // STOP ends the stream; DTR asserted stops the motor.
  (void)l.port.write(Bytes{0xA5, 0x25});
  (void)l.read_after(Duration::milliseconds(5));
  EXPECT_TRUE(l.read_after(Duration::milliseconds(100)).empty());
  l.port.set_dtr(true).ok();
  EXPECT_FALSE(l.emulator.motor_on());
}

TEST(RplidarEmulator, ExpressCapsulesCarryValidChecksums) {
  Line l;
  l.port.set_dtr(false).ok();
  const Bytes start = l.exchange({0xA5, 0x82, 0x05, 0, 0, 0, 0, 0, 0x22}, Duration::milliseconds(900));
  ASSERT_EQ(head(start, 7), (Bytes{0xA5, 0x5A, 0x54, 0x00, 0x00, 0x40, 0x82}));
  const Bytes capsules = l.read_after(Duration::seconds(1));
  ASSERT_GT(capsules.size(), 84u * 100);
  for (std::size_t i = 0; i + 84 <= capsules.size(); i += 84) {
    EXPECT_EQ(capsules[i] >> 4, 0xA);
    EXPECT_EQ(capsules[i + 1] >> 4, 0x5);
    std::uint8_t x = 0;
    for (std::size_t k = 2; k < 84; ++k) x ^= capsules[i + k];
    EXPECT_EQ(x, static_cast<std::uint8_t>((capsules[i] & 0xF) | ((capsules[i + 1] & 0xF) << 4)));
  }
}

TEST(RplidarEmulator, ResetRebootsWithABanner) {
  Line l;
  l.emulator.set_health(2, 0x8001);
  (void)l.port.write(Bytes{0xA5, 0x40});
  EXPECT_TRUE(l.exchange({0xA5, 0x52}, Duration::milliseconds(100)).empty());  // rebooting: deaf
  const Bytes banner = l.read_after(Duration::milliseconds(600));
  EXPECT_GT(banner.size(), 10u);
  EXPECT_EQ(banner[0], 'R');
  EXPECT_EQ(l.exchange({0xA5, 0x52}), (Bytes{0xA5, 0x5A, 0x03, 0, 0, 0, 0x06, 0, 0, 0}));
}

}  // namespace
}  // namespace strata::sim

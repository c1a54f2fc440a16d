// The GNSS driver against the emulated receiver through the software serial line, in virtual time.
#include <gtest/gtest.h>

#include <cmath>

#include "strata/core/alloc_guard.hpp"
#include "strata/drivers/gnss/gnss_driver.hpp"
#include "strata/hal/soft/soft_serial_port.hpp"
#include "strata/sim/ubx_gnss_emulator.hpp"

namespace strata {
namespace {

using namespace core::literals;
using drivers::gnss::GnssDriver;
using drivers::gnss::GnssFix;

struct Rig {
  explicit Rig(const sim::GnssEmulatorConfig& config, hal::soft::FaultPlan faults = {})
      : emulator(config), port("soft:gnss", clock, emulator, 115200, 4096, faults), driver("gnss0", port) {}

  // Steps the driver every 10 ms for `span`, collecting fixes.
  template <typename F>
  void run(core::Duration span, F&& on_fix) {
    const core::Timestamp end = clock.now() + span;
    while (clock.now() < end) {
      clock.advance_to(clock.now() + 10_ms);
      driver.step(clock.now());
      GnssFix fix;
      while (driver.fixes().try_pop(fix)) on_fix(fix);
    }
  }

  core::SimulatedClock clock;
  sim::UbxGnssEmulator emulator;
  hal::soft::SoftSerialPort port;
  GnssDriver driver;
};

double horizontal_error_m(const sim::UbxGnssEmulator& e, const GnssFix& fix) {
  double lat = 0, lon = 0, h = 0;
  // The solution describes the epoch it was computed for: at most one 10 ms step before the read.
  e.truth_at(fix.time, lat, lon, h);
  const double dn = (fix.pvt.latitude_deg - lat) * 111132.95;
  const double de = (fix.pvt.longitude_deg - lon) * 111319.49 * std::cos(lat * 3.14159265358979 / 180.0);
  return std::hypot(dn, de);
}

TEST(GnssEndToEnd, StandardFixesAtTheirRateWithMetreErrors) {
  sim::GnssEmulatorConfig config;
  config.velocity_east_mps = 2.0;
  Rig rig(config);
  int fixes = 0;
  double sum_sq = 0;
  rig.run(60_s, [&](const GnssFix& f) {
    ++fixes;
    EXPECT_EQ(f.pvt.fix_type, drivers::gnss::FixType::fix_3d);
    const double e = horizontal_error_m(rig.emulator, f);
    sum_sq += e * e;
  });
  EXPECT_NEAR(fixes, 300, 1);  // 5 Hz
  const double rms = std::sqrt(sum_sq / fixes);
  EXPECT_GT(rms, 0.1);  // metre-level noise is there...
  EXPECT_LT(rms, 4.0);  // ...and bounded
  const auto s = rig.driver.stats();
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.errors(), 0u);
  EXPECT_EQ(s.queue_drops, 0u);
}

TEST(GnssEndToEnd, RtkFixedIsCentimetreLevel) {
  sim::GnssEmulatorConfig config;
  config.quality = sim::GnssQuality::rtk_fixed;
  Rig rig(config);
  double worst = 0;
  rig.run(20_s, [&](const GnssFix& f) {
    EXPECT_EQ(f.pvt.carrier, drivers::gnss::CarrierSolution::rtk_fixed);
    EXPECT_LT(f.pvt.horizontal_accuracy_m, 0.05);
    worst = std::max(worst, horizontal_error_m(rig.emulator, f));
  });
  EXPECT_LT(worst, 0.06);
}

TEST(GnssEndToEnd, OutageGivesNoFixSolutionsThenRecovers) {
  sim::GnssEmulatorConfig config;
  ASSERT_TRUE(config.outages.push_back({core::Timestamp{} + 10_s, core::Timestamp{} + 15_s}));
  Rig rig(config);
  int no_fix = 0, fix_after = 0;
  rig.run(20_s, [&](const GnssFix& f) {
    if (f.pvt.fix_type == drivers::gnss::FixType::none) {
      ++no_fix;
      EXPECT_TRUE(f.pvt.invalid_llh);
    } else if (f.time > core::Timestamp{} + 15_s) {
      ++fix_after;
    }
  });
  EXPECT_EQ(no_fix, 25);
  EXPECT_GT(fix_after, 20);
}

TEST(GnssEndToEnd, UnpluggedReceiverIsAnOutageAndCorruptionIsCounted) {
  hal::soft::FaultPlan faults;
  faults.corrupt_probability = 0.0005;  // per byte: about one frame in 20
  faults.seed = 4;
  ASSERT_TRUE(faults.unplugs.push_back({core::Timestamp{} + 20_s, core::Timestamp{} + 25_s}));
  Rig rig(sim::GnssEmulatorConfig{}, faults);
  int fixes = 0;
  bool seen_disconnected = false;
  const core::Timestamp end = core::Timestamp{} + 40_s;
  while (rig.clock.now() < end) {
    rig.run(100_ms, [&](const GnssFix&) { ++fixes; });
    seen_disconnected |= !rig.driver.stats().connected;
  }
  const auto s = rig.driver.stats();
  EXPECT_TRUE(seen_disconnected);
  EXPECT_TRUE(s.connected);  // back after the replug
  EXPECT_EQ(s.outages, 1u);
  EXPECT_GT(s.read_errors, 0u);
  EXPECT_GT(s.checksum_errors + s.parse_errors, 3u);
  EXPECT_GT(fixes, 150);  // 200 epochs less the 25 unplugged and the corrupted
  EXPECT_LT(fixes, 175);
}

TEST(GnssEndToEnd, SteadyStateAllocatesNothing) {
  Rig rig(sim::GnssEmulatorConfig{});
  rig.run(1_s, [](const GnssFix&) {});
  core::ScopedAllocationFreeze freeze;
  int fixes = 0;
  rig.run(30_s, [&](const GnssFix&) { ++fixes; });
  EXPECT_EQ(freeze.allocations(), 0u);
  EXPECT_EQ(fixes, 150);
}

}  // namespace
}  // namespace strata

// The DroneCAN gimbal driver against the emulated gimbal node on the software CAN bus, in virtual time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "strata/core/alloc_guard.hpp"
#include "strata/drivers/gimbal/gimbal_driver.hpp"
#include "strata/hal/soft/soft_can_bus.hpp"
#include "strata/sim/dronecan_gimbal_emulator.hpp"

namespace strata {
namespace {

using namespace core::literals;
using drivers::gimbal::GimbalDriver;
using drivers::gimbal::GimbalLink;
using drivers::gimbal::Quaternion;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
const Quaternion kNadir = drivers::gimbal::from_pitch(-3.14159265358979323846 / 2);

Quaternion q_of(const sim::GimbalQuaternion& q) { return {q.x, q.y, q.z, q.w}; }

struct Rig {
  explicit Rig(sim::GimbalEmulatorConfig config = {}, hal::soft::FaultPlan faults = {})
      : emulator(config), bus("soft:can0", clock, 1000000, faults), driver("gimbal0", bus, clock) {
    EXPECT_TRUE(bus.attach(emulator).ok());
    EXPECT_TRUE(driver.start().ok());
  }
  // Steps the driver every `period` for `span`, calling on_step(now) after each step.
  template <typename F>
  void run(core::Duration span, core::Duration period, F&& on_step) {
    const core::Timestamp end = clock.now() + span;
    while (clock.now() < end) {
      clock.advance_to(clock.now() + period);
      driver.step(clock.now());
      on_step(clock.now());
    }
  }
  void run(core::Duration span, core::Duration period = 2_ms) {
    run(span, period, [](core::Timestamp) {});
  }
  double truth_error_deg(core::Timestamp t, const Quaternion& q) const {
    return drivers::gimbal::angle_between(q_of(emulator.truth_at(t)), q) * kRadToDeg;
  }

  core::SimulatedClock clock{core::Timestamp{} + 1_s};
  sim::DroneCanGimbalEmulator emulator;
  hal::soft::SoftCanBus bus;
  GimbalDriver driver;
};

TEST(GimbalEndToEnd, ConvergesToNadirWithStatusAtFiftyHertz) {
  Rig rig;
  std::uint64_t samples_at_1s = 0;
  rig.run(1_s);
  samples_at_1s = rig.driver.stats().status_messages;
  rig.run(2_s);
  const auto s = rig.driver.stats();
  EXPECT_NEAR(static_cast<double>(s.status_messages - samples_at_1s), 100.0, 1.0);  // 50 Hz over 2 s
  EXPECT_EQ(s.link, GimbalLink::online);
  EXPECT_EQ(s.errors(), 0u);
  EXPECT_EQ(s.unknown_types + s.other_nodes + s.transfer_id_gaps + s.missed_starts, 0u);
  EXPECT_GE(s.heartbeats_received, 3u);
  EXPECT_EQ(s.gimbal_uptime_sec, 2u);
  EXPECT_NEAR(static_cast<double>(s.commands_sent), 30.0, 1.0);  // 10 Hz
  EXPECT_EQ(s.heartbeats_sent, 4u);  // at 0, 1, 2 and 3 s
  EXPECT_EQ(rig.emulator.commands_received(), s.commands_sent);
  EXPECT_EQ(rig.emulator.command_errors(), 0u);
  // Truth has settled on nadir and the driver's latest sample says so within jitter and float16.
  EXPECT_LT(drivers::gimbal::angle_between(q_of(rig.emulator.truth_at(rig.clock.now())), kNadir) * kRadToDeg, 0.01);
  ASSERT_FALSE(rig.driver.samples().empty());
  EXPECT_LT(drivers::gimbal::angle_between(rig.driver.samples().newest().q_body_camera, kNadir) * kRadToDeg, 0.3);
  EXPECT_EQ(rig.driver.samples().newest().mode, drivers::gimbal::GimbalMode::orientation_body_frame);
}

TEST(GimbalEndToEnd, InterpolatedAttitudeFollowsTruthThroughTheSlew) {
  Rig rig;
  double worst_slew = 0, worst_settled = 0, sum_sq = 0;
  int n = 0;
  // Query 25 ms (one Status period and some) behind "now" so that the samples around the time are buffered.
  rig.run(4_s, 1_ms, [&](core::Timestamp now) {
    const core::Timestamp t = now - 25_ms;
    const auto q = rig.driver.attitude_at(t);
    if (!q.ok()) return;
    const double e = rig.truth_error_deg(t, q.value());
    sum_sq += e * e;
    ++n;
    if (t < core::Timestamp{} + 2_s) worst_slew = std::max(worst_slew, e);
    else worst_settled = std::max(worst_settled, e);
  });
  RecordProperty("worst_slew_deg", std::to_string(worst_slew));
  RecordProperty("worst_settled_deg", std::to_string(worst_settled));
  RecordProperty("rms_deg", std::to_string(std::sqrt(sum_sq / n)));
  EXPECT_GT(n, 3900);
  EXPECT_LT(worst_slew, 0.6);  // 600 deg/s at the start of the slew, sampled at 50 Hz
  EXPECT_LT(worst_settled, 0.3);  // jitter 0.05 deg/axis plus float16 steps
  EXPECT_LT(std::sqrt(sum_sq / n), 0.15);
  // Outside the buffered span there is no answer.
  EXPECT_FALSE(rig.driver.attitude_at(rig.clock.now() + 1_ms).ok());
  EXPECT_FALSE(rig.driver.attitude_at(core::Timestamp{}).ok());
  EXPECT_TRUE(rig.driver.attitude_at(rig.driver.samples().newest().time).ok());
}

TEST(GimbalEndToEnd, HeartbeatLossIsDetectedAndRecovered) {
  Rig rig;
  rig.run(3_s);
  ASSERT_EQ(rig.driver.stats().link, GimbalLink::online);
  rig.emulator.set_heartbeat_enabled(false);
  core::Timestamp stopped = rig.clock.now(), offline_at{};
  rig.run(5_s, 5_ms, [&](core::Timestamp now) {
    if (offline_at.ns == 0 && rig.driver.stats().link == GimbalLink::offline) offline_at = now;
  });
  ASSERT_NE(offline_at.ns, 0);
  // The last heartbeat came at most 1 s before the stop; offline 3 s after it.
  EXPECT_GE(offline_at - stopped, 2_s);
  EXPECT_LE(offline_at - stopped, 3_s + 10_ms);
  EXPECT_EQ(rig.driver.stats().offline_events, 1u);
  EXPECT_GT(rig.driver.stats().status_messages, 350u);  // attitude kept flowing meanwhile
  rig.emulator.set_heartbeat_enabled(true);
  rig.run(1100_ms, 5_ms);
  const auto s = rig.driver.stats();
  EXPECT_EQ(s.link, GimbalLink::online);
  EXPECT_EQ(s.offline_events, 1u);
  EXPECT_EQ(s.errors(), 0u);
}

TEST(GimbalEndToEnd, DroppedFramesAreCountedAndSurvived) {
  hal::soft::FaultPlan faults;
  faults.drop_probability = 0.03;
  faults.seed = 7;
  Rig rig(sim::GimbalEmulatorConfig{}, faults);
  rig.run(20_s, 3_ms);
  const auto s = rig.driver.stats();
  const std::uint64_t dropped = rig.bus.fault_counters().dropped;
  EXPECT_GT(dropped, 50u);
  const std::uint64_t sent = rig.emulator.status_sent();
  RecordProperty("frames_dropped", static_cast<int>(dropped));
  RecordProperty("status_sent", static_cast<int>(sent));
  RecordProperty("status_received", static_cast<int>(s.status_messages));
  RecordProperty("transfer_errors", static_cast<int>(s.toggle_errors + s.crc_errors + s.missed_starts));
  // Each Status is three frames: about 9 % are lost, never more than the frames dropped.
  EXPECT_GT(s.status_messages, sent * 85 / 100);
  EXPECT_LT(s.status_messages, sent * 97 / 100);
  EXPECT_GE(s.status_messages + dropped, sent);
  EXPECT_GT(s.toggle_errors + s.crc_errors + s.missed_starts, 10u);
  EXPECT_GT(s.transfer_id_gaps, 10u);
  EXPECT_EQ(s.link, GimbalLink::online);  // three heartbeats in a row are never all lost here
  EXPECT_EQ(s.offline_events, 0u);
  EXPECT_LT(drivers::gimbal::angle_between(rig.driver.samples().newest().q_body_camera, kNadir) * kRadToDeg, 0.3);
}

TEST(GimbalEndToEnd, CorruptedCrcsAreCountedExactly) {
  Rig rig;
  rig.run(1_s);
  const auto before = rig.driver.stats();
  rig.emulator.corrupt_next_status_crcs(5);
  rig.run(1_s);
  const auto s = rig.driver.stats();
  EXPECT_EQ(s.crc_errors, 5u);
  EXPECT_NEAR(static_cast<double>(s.status_messages - before.status_messages), 45.0, 1.0);
}

TEST(GimbalEndToEnd, SteadyStateAllocatesNothing) {
  Rig rig;
  rig.run(1_s);
  core::ScopedAllocationFreeze freeze;
  int answered = 0;
  rig.run(12_s, 2_ms, [&](core::Timestamp now) {
    if (rig.driver.attitude_at(now - 25_ms).ok()) ++answered;
    (void)rig.driver.stats();
  });
  EXPECT_EQ(freeze.allocations(), 0u);
  EXPECT_GT(answered, 5900);
  EXPECT_GT(rig.driver.stats().status_messages, 640u);
}

TEST(GimbalEndToEnd, SameSeedGivesBitIdenticalSamples) {
  Rig a, b;
  a.run(3_s);
  b.run(3_s);
  ASSERT_EQ(a.driver.samples().size(), b.driver.samples().size());
  for (std::size_t i = 0; i < a.driver.samples().size(); ++i) {
    const auto& x = a.driver.samples()[i];
    const auto& y = b.driver.samples()[i];
    ASSERT_EQ(x.time, y.time);
    ASSERT_EQ(std::memcmp(&x.q_body_camera, &y.q_body_camera, sizeof(Quaternion)), 0);
  }
}

// Another node on the bus: records what the host sends and talks itself (a NodeStatus, which the
// driver's filters pass, and a message of a type they keep out).
class BusPeer final : public hal::soft::CanNodeEmulator {
 public:
  void on_frame(const hal::CanFrame& frame, core::Timestamp) override { (void)host_frames.push_back(frame); }
  void produce_frames(core::Timestamp now, hal::soft::CanFrameSink& bus) override {
    while (next_ <= now) {
      hal::CanFrame hb;
      hb.id = drivers::gimbal::encode_message_id({24, drivers::gimbal::kNodeStatusDataTypeId, 50});
      hb.dlc = 8;
      hb.data = {5, 0, 0, 0, 0, 0, 0, static_cast<std::uint8_t>(0xC0 | tid_)};
      bus.transmit(hb, next_);
      hal::CanFrame other = hb;
      other.id = drivers::gimbal::encode_message_id({24, 1063, 50});  // ahrs.Solution: not ours
      bus.transmit(other, next_);
      tid_ = static_cast<std::uint8_t>((tid_ + 1) & 0x1F);
      next_ += 1_s;
    }
  }
  core::StaticVector<hal::CanFrame, 128> host_frames;

 private:
  core::Timestamp next_ = core::Timestamp{} + 1500_ms;  // then at 2.5 s
  std::uint8_t tid_ = 0;
};

TEST(GimbalEndToEnd, HostTrafficIsWellFormedAndForeignTrafficIsFiltered) {
  Rig rig;
  BusPeer peer;
  ASSERT_TRUE(rig.bus.attach(peer).ok());
  rig.run(2_s);
  int heartbeats = 0, command_frames = 0;
  drivers::gimbal::Reassembler reassembler;
  std::uint8_t expected_command_tid = 0;
  for (const hal::CanFrame& f : peer.host_frames) {
    const auto id = drivers::gimbal::decode_message_id(f.id);
    ASSERT_TRUE(id.has_value());
    EXPECT_EQ(id->source_node, 10);
    drivers::gimbal::Transfer t;
    if (id->data_type_id == drivers::gimbal::kNodeStatusDataTypeId) {
      ASSERT_EQ(reassembler.accept(f, drivers::gimbal::kNodeStatusSignature, t), drivers::gimbal::RxOutcome::complete);
      const auto ns = drivers::gimbal::decode_node_status(t.payload.span());
      ASSERT_TRUE(ns.ok());
      EXPECT_EQ(ns.value().uptime_sec, static_cast<std::uint32_t>(heartbeats));
      EXPECT_EQ(t.transfer_id, heartbeats);
      ++heartbeats;
      continue;
    }
    ASSERT_EQ(id->data_type_id, drivers::gimbal::kAngularCommandDataTypeId);
    EXPECT_EQ(id->priority, drivers::gimbal::kPriorityMedium);
    ++command_frames;
    if (reassembler.accept(f, drivers::gimbal::kAngularCommandSignature, t) != drivers::gimbal::RxOutcome::complete) continue;
    EXPECT_EQ(t.transfer_id, expected_command_tid);
    expected_command_tid = static_cast<std::uint8_t>((expected_command_tid + 1) & 0x1F);
    ASSERT_EQ(t.payload.size(), 10u);
    EXPECT_EQ(t.payload[1], 1);  // ORIENTATION_FIXED_FRAME
    EXPECT_EQ(t.payload[5], 0xB9);  // y = -0.7071 (0xB9A8)
    EXPECT_EQ(t.payload[4], 0xA8);
  }
  EXPECT_EQ(heartbeats, 3);       // at 1, 2 and 3 s
  EXPECT_EQ(command_frames, 42);  // 21 commands (1.0 to 3.0 s at 10 Hz), two frames each
  EXPECT_EQ(reassembler.counters().crc_errors + reassembler.counters().toggle_errors, 0u);
  const auto s = rig.driver.stats();
  EXPECT_EQ(s.other_nodes, 2u);     // the peer's NodeStatus at 1.5 s and 2.5 s passed the filter...
  EXPECT_EQ(s.unknown_types, 0u);   // ...its other message did not
  EXPECT_EQ(rig.bus.counters().filtered_out, 2u);
}

}  // namespace
}  // namespace strata

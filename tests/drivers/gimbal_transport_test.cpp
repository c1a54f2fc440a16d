// DroneCAN transport: ids, tail bytes, the signed CRC, the sensor-protocols.md §5.4 worked examples
// byte for byte in both directions, and reassembly under loss, reordering and corruption.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "strata/drivers/gimbal/dronecan_transport.hpp"
#include "strata/drivers/gimbal/float16.hpp"
#include "strata/drivers/gimbal/gimbal_messages.hpp"

namespace strata::drivers::gimbal {
namespace {

using namespace core::literals;

hal::CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> bytes, core::Timestamp t = {}) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  f.time = t;
  return f;
}

std::vector<std::uint8_t> bytes_of(const hal::CanFrame& f) { return {f.data.begin(), f.data.begin() + f.dlc}; }

// §5.4: Status from node 42, priority 24, tid 0, gimbal 0, mode 2, q = (0, -0.7071, 0, 0.7071).
const std::vector<std::uint8_t> kStatusPayload{0x00, 0x02, 0x00, 0x00, 0xa8, 0xb9, 0x00, 0x00, 0xa8, 0x39};
const std::vector<std::uint8_t> kStatusFrame1{0xe5, 0xd5, 0x00, 0x02, 0x00, 0x00, 0xa8, 0x80};
const std::vector<std::uint8_t> kStatusFrame2{0xb9, 0x00, 0x00, 0xa8, 0x39, 0x60};
constexpr std::uint32_t kStatusCanId = 0x1804142A;
const std::vector<std::uint8_t> kCommandFrame1{0xb7, 0xf1, 0x00, 0x02, 0x00, 0x00, 0x24, 0x85};
const std::vector<std::uint8_t> kCommandFrame2{0xb4, 0x00, 0x00, 0xba, 0x3b, 0x65};
constexpr std::uint32_t kCommandCanId = 0x1004102A;

TEST(DronecanId, EncodesAndDecodesMessageIds) {
  EXPECT_EQ(encode_message_id({24, kStatusDataTypeId, 42}), kStatusCanId);
  EXPECT_EQ(encode_message_id({16, kAngularCommandDataTypeId, 42}), kCommandCanId);
  const auto id = decode_message_id(kStatusCanId);
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(id->priority, 24);
  EXPECT_EQ(id->data_type_id, 1044);
  EXPECT_EQ(id->source_node, 42);
  EXPECT_FALSE(decode_message_id(kStatusCanId | 0x80).has_value());  // service frame
  EXPECT_FALSE(decode_message_id(0x18041400).has_value());          // anonymous
  EXPECT_FALSE(decode_message_id(0x20000000).has_value());          // wider than 29 bits
}

TEST(DronecanTail, RoundTrips) {
  EXPECT_EQ(encode_tail({true, false, false, 0}), 0x80);
  EXPECT_EQ(encode_tail({false, true, true, 0}), 0x60);
  EXPECT_EQ(encode_tail({true, true, false, 31}), 0xDF);
  const TailByte t = decode_tail(0xA5);
  EXPECT_TRUE(t.start_of_transfer);
  EXPECT_FALSE(t.end_of_transfer);
  EXPECT_TRUE(t.toggle);
  EXPECT_EQ(t.transfer_id, 5);
}

TEST(DronecanCrc, MatchesCcittFalseCheckValueAndTheWorkedExample) {
  const std::array<std::uint8_t, 9> check{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16_add(0xFFFF, check), 0x29B1);  // CRC-16/CCITT-FALSE catalogue check value
  EXPECT_EQ(transfer_crc(kStatusSignature, kStatusPayload), 0xD5E5);
}

TEST(DronecanEncode, ReproducesTheStatusWorkedExample) {
  std::array<hal::CanFrame, 4> out;
  ASSERT_EQ(encode_transfer({24, kStatusDataTypeId, 42}, 0, kStatusSignature, kStatusPayload, out), 2u);
  EXPECT_EQ(out[0].id, kStatusCanId);
  EXPECT_TRUE(out[0].extended);
  EXPECT_EQ(bytes_of(out[0]), kStatusFrame1);
  EXPECT_EQ(out[1].id, kStatusCanId);
  EXPECT_EQ(bytes_of(out[1]), kStatusFrame2);
}

TEST(DronecanEncode, ReproducesTheAngularCommandWorkedExample) {
  const double half = 15.0 * 3.14159265358979323846 / 180.0;
  AngularCommand cmd;
  cmd.gimbal_id = 0;
  cmd.mode = GimbalMode::orientation_body_frame;
  cmd.quaternion = {0.0f, static_cast<float>(-std::sin(half)), 0.0f, static_cast<float>(std::cos(half))};
  std::array<std::uint8_t, kAngularCommandBytes> payload;
  encode_angular_command(cmd, payload);
  std::array<hal::CanFrame, 2> out;
  ASSERT_EQ(encode_transfer({16, kAngularCommandDataTypeId, 42}, 5, kAngularCommandSignature, payload, out), 2u);
  EXPECT_EQ(out[0].id, kCommandCanId);
  EXPECT_EQ(bytes_of(out[0]), kCommandFrame1);
  EXPECT_EQ(bytes_of(out[1]), kCommandFrame2);
}

TEST(DronecanEncode, SingleFrameHasNoCrcAndLongTransfersAlternateTheToggle) {
  std::array<hal::CanFrame, 8> out;
  const std::array<std::uint8_t, 7> seven{1, 2, 3, 4, 5, 6, 7};
  ASSERT_EQ(encode_transfer({24, kNodeStatusDataTypeId, 10}, 3, kNodeStatusSignature, seven, out), 1u);
  EXPECT_EQ(bytes_of(out[0]), (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 0xC3}));
  std::array<std::uint8_t, 28> big{};
  ASSERT_EQ(encode_transfer({24, kStatusDataTypeId, 42}, 9, kStatusSignature, big, out), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const TailByte t = decode_tail(out[i].data[out[i].dlc - 1u]);
    EXPECT_EQ(t.start_of_transfer, i == 0);
    EXPECT_EQ(t.end_of_transfer, i == 4);
    EXPECT_EQ(t.toggle, i % 2 == 1);
    EXPECT_EQ(t.transfer_id, 9);
  }
  EXPECT_EQ(out[4].dlc, 3);  // 30 bytes = 4 x 7 + 2
  std::array<hal::CanFrame, 1> small;
  EXPECT_EQ(encode_transfer({24, kStatusDataTypeId, 42}, 0, kStatusSignature, big, small), 0u);
}

TEST(DronecanReassembly, AcceptsTheStatusWorkedExample) {
  Reassembler r;
  Transfer t;
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame1, core::Timestamp{} + 1_ms), kStatusSignature, t),
            RxOutcome::in_progress);
  ASSERT_EQ(r.accept(frame(kStatusCanId, kStatusFrame2, core::Timestamp{} + 2_ms), kStatusSignature, t),
            RxOutcome::complete);
  EXPECT_EQ(t.id.source_node, 42);
  EXPECT_EQ(t.id.data_type_id, 1044);
  EXPECT_EQ(t.id.priority, 24);
  EXPECT_EQ(t.time, core::Timestamp{} + 1_ms);  // the first frame's receive time
  EXPECT_EQ(std::vector<std::uint8_t>(t.payload.begin(), t.payload.end()), kStatusPayload);
  const auto s = decode_status(t.payload.span());
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.value().mode, GimbalMode::orientation_body_frame);
  EXPECT_NEAR(s.value().camera_orientation_in_body.y, -0.7071, 1e-3);
  EXPECT_NEAR(s.value().camera_orientation_in_body.w, 0.7071, 1e-3);
  EXPECT_TRUE(s.value().covariance.empty());
  EXPECT_EQ(r.counters().completed, 1u);
}

TEST(DronecanReassembly, AcceptsTheAngularCommandWorkedExample) {
  Reassembler r;
  Transfer t;
  EXPECT_EQ(r.accept(frame(kCommandCanId, kCommandFrame1), kAngularCommandSignature, t), RxOutcome::in_progress);
  ASSERT_EQ(r.accept(frame(kCommandCanId, kCommandFrame2), kAngularCommandSignature, t), RxOutcome::complete);
  EXPECT_EQ(t.transfer_id, 5);
  EXPECT_EQ(t.payload.size(), 10u);
  EXPECT_NEAR(half_to_float(static_cast<std::uint16_t>(t.payload[4] | (t.payload[5] << 8))), -0.2588f, 1e-3f);
}

// A 5-frame Status transfer (28-byte payload) from `node` with transfer id `tid`.
std::array<hal::CanFrame, 5> long_status(std::uint8_t node, std::uint8_t tid, std::uint8_t fill) {
  std::array<std::uint8_t, 28> payload{};
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(fill + i);
  std::array<hal::CanFrame, 5> out;
  EXPECT_EQ(encode_transfer({24, kStatusDataTypeId, node}, tid, kStatusSignature, payload, out), 5u);
  return out;
}

TEST(DronecanReassembly, LostMiddleFrameIsAToggleErrorAndTheNextTransferSucceeds) {
  Reassembler r;
  Transfer t;
  const auto a = long_status(42, 0, 0);
  EXPECT_EQ(r.accept(a[0], kStatusSignature, t), RxOutcome::in_progress);
  EXPECT_EQ(r.accept(a[2], kStatusSignature, t), RxOutcome::toggle_error);  // a[1] lost
  EXPECT_EQ(r.accept(a[3], kStatusSignature, t), RxOutcome::missed_start);
  EXPECT_EQ(r.accept(a[4], kStatusSignature, t), RxOutcome::missed_start);
  const auto b = long_status(42, 1, 7);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(r.accept(b[i], kStatusSignature, t), RxOutcome::in_progress);
  ASSERT_EQ(r.accept(b[4], kStatusSignature, t), RxOutcome::complete);
  EXPECT_EQ(t.payload[0], 7);
  EXPECT_EQ(r.counters().toggle_errors, 1u);
  EXPECT_EQ(r.counters().missed_start, 2u);
  EXPECT_EQ(r.counters().completed, 1u);
}

TEST(DronecanReassembly, TwoLostFramesAreCaughtByTheCrc) {
  Reassembler r;
  Transfer t;
  const auto a = long_status(42, 0, 0);
  EXPECT_EQ(r.accept(a[0], kStatusSignature, t), RxOutcome::in_progress);
  EXPECT_EQ(r.accept(a[3], kStatusSignature, t), RxOutcome::in_progress);  // a[1], a[2] lost: toggle still fits
  EXPECT_EQ(r.accept(a[4], kStatusSignature, t), RxOutcome::crc_error);
}

TEST(DronecanReassembly, WrongToggleOnTheFirstFrameIsRefused) {
  Reassembler r;
  Transfer t;
  auto f = frame(kStatusCanId, kStatusFrame1);
  f.data[7] |= 0x20;
  EXPECT_EQ(r.accept(f, kStatusSignature, t), RxOutcome::toggle_error);
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame2), kStatusSignature, t), RxOutcome::missed_start);
}

TEST(DronecanReassembly, RepeatedFrameIsAToggleError) {
  Reassembler r;
  Transfer t;
  const auto a = long_status(42, 0, 0);
  EXPECT_EQ(r.accept(a[0], kStatusSignature, t), RxOutcome::in_progress);
  EXPECT_EQ(r.accept(a[1], kStatusSignature, t), RxOutcome::in_progress);
  EXPECT_EQ(r.accept(a[1], kStatusSignature, t), RxOutcome::toggle_error);
}

TEST(DronecanReassembly, BadCrcAndWrongSignatureAreCrcErrors) {
  Reassembler r;
  Transfer t;
  auto f2 = frame(kStatusCanId, kStatusFrame2);
  f2.data[0] ^= 0x01;  // one payload bit
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame1), kStatusSignature, t), RxOutcome::in_progress);
  EXPECT_EQ(r.accept(f2, kStatusSignature, t), RxOutcome::crc_error);
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame1), kAngularCommandSignature, t), RxOutcome::in_progress);
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame2), kAngularCommandSignature, t), RxOutcome::crc_error);
  EXPECT_EQ(r.counters().crc_errors, 2u);
}

TEST(DronecanReassembly, WrongTransferIdDropsTheTransfer) {
  Reassembler r;
  Transfer t;
  const auto a = long_status(42, 3, 0);
  const auto b = long_status(42, 4, 0);
  EXPECT_EQ(r.accept(a[0], kStatusSignature, t), RxOutcome::in_progress);
  EXPECT_EQ(r.accept(b[1], kStatusSignature, t), RxOutcome::wrong_transfer_id);
  EXPECT_EQ(r.counters().transfer_id_errors, 1u);
}

TEST(DronecanReassembly, InterleavedTransfersFromTwoNodesBothComplete) {
  Reassembler r;
  Transfer t;
  const auto a = long_status(42, 0, 10);
  const auto b = long_status(43, 17, 20);
  int complete = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    if (r.accept(a[i], kStatusSignature, t) == RxOutcome::complete) {
      ++complete;
      EXPECT_EQ(t.id.source_node, 42);
      EXPECT_EQ(t.payload[0], 10);
    }
    if (r.accept(b[i], kStatusSignature, t) == RxOutcome::complete) {
      ++complete;
      EXPECT_EQ(t.id.source_node, 43);
      EXPECT_EQ(t.transfer_id, 17);
      EXPECT_EQ(t.payload[0], 20);
    }
  }
  EXPECT_EQ(complete, 2);
  EXPECT_EQ(r.counters().crc_errors + r.counters().toggle_errors, 0u);
}

TEST(DronecanReassembly, TransferOlderThanTwoSecondsTimesOut) {
  Reassembler r;
  Transfer t;
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame1, core::Timestamp{}), kStatusSignature, t), RxOutcome::in_progress);
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame2, core::Timestamp{} + 2100_ms), kStatusSignature, t),
            RxOutcome::timed_out);
  // expire() abandons a stalled transfer without waiting for its next frame.
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame1, core::Timestamp{} + 3_s), kStatusSignature, t), RxOutcome::in_progress);
  r.expire(core::Timestamp{} + 4_s);
  EXPECT_EQ(r.counters().timeouts, 1u);
  r.expire(core::Timestamp{} + 5100_ms);
  EXPECT_EQ(r.counters().timeouts, 2u);
  EXPECT_EQ(r.accept(frame(kStatusCanId, kStatusFrame2, core::Timestamp{} + 5200_ms), kStatusSignature, t),
            RxOutcome::missed_start);
}

TEST(DronecanReassembly, CountsTransferIdGapsAndRefusesNonMessages) {
  Reassembler r;
  Transfer t;
  const std::vector<std::uint8_t> hb{0, 0, 0, 0, 0, 0, 0};
  auto single = [&](std::uint8_t tid) {
    auto bytes = hb;
    bytes.push_back(static_cast<std::uint8_t>(0xC0 | tid));
    return frame(encode_message_id({24, kNodeStatusDataTypeId, 42}), bytes);
  };
  EXPECT_EQ(r.accept(single(30), kNodeStatusSignature, t), RxOutcome::complete);
  EXPECT_EQ(r.accept(single(31), kNodeStatusSignature, t), RxOutcome::complete);
  EXPECT_EQ(r.accept(single(0), kNodeStatusSignature, t), RxOutcome::complete);  // wraps
  EXPECT_EQ(r.counters().transfer_id_gaps, 0u);
  EXPECT_EQ(r.accept(single(3), kNodeStatusSignature, t), RxOutcome::complete);
  EXPECT_EQ(r.counters().transfer_id_gaps, 1u);
  auto standard = single(4);
  standard.extended = false;
  EXPECT_EQ(r.accept(standard, kNodeStatusSignature, t), RxOutcome::not_message);
  auto service = single(4);
  service.id |= 0x80;
  EXPECT_EQ(r.accept(service, kNodeStatusSignature, t), RxOutcome::not_message);
}

TEST(DronecanReassembly, RunsOutOfSlotsWithoutCrashing) {
  Reassembler r;
  Transfer t;
  for (std::uint8_t node = 1; node <= Reassembler::kSlots; ++node) {
    EXPECT_EQ(r.accept(long_status(node, 0, 0)[0], kStatusSignature, t), RxOutcome::in_progress);
  }
  EXPECT_EQ(r.accept(long_status(100, 0, 0)[0], kStatusSignature, t), RxOutcome::no_slot);
  EXPECT_EQ(r.counters().no_slot, 1u);
}

}  // namespace
}  // namespace strata::drivers::gimbal

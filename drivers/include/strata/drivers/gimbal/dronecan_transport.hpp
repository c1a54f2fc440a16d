#pragma once
// DroneCAN (UAVCAN v0) transport on classic CAN 2.0B: 29-bit message ids, tail bytes, the transfer
// CRC (CRC-16-CCITT-FALSE seeded with the data type signature), a fixed-capacity reassembler for
// multi-frame transfers and an encoder that splits a transfer into frames. Message frames only;
// service and anonymous frames are recognised and refused.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "strata/core/static_vector.hpp"
#include "strata/core/time.hpp"
#include "strata/hal/can_bus.hpp"

namespace strata::drivers::gimbal {

inline constexpr std::size_t kMaxTransferPayload = 64;  // the largest message this driver handles
inline constexpr core::Duration kTransferTimeout = core::Duration::seconds(2);
inline constexpr std::uint8_t kPriorityHigh = 8, kPriorityMedium = 16, kPriorityLow = 24;

struct MessageId {
  std::uint8_t priority = 0;       // 0..31, 0 highest
  std::uint16_t data_type_id = 0;
  std::uint8_t source_node = 0;    // 1..127
};

// [28:24] priority, [23:8] data type id, [7] service = 0, [6:0] source node.
constexpr std::uint32_t encode_message_id(const MessageId& m) {
  return (static_cast<std::uint32_t>(m.priority & 0x1F) << 24) | (static_cast<std::uint32_t>(m.data_type_id) << 8) |
         (m.source_node & 0x7Fu);
}
// Empty for service frames, anonymous messages (source 0) and ids wider than 29 bits.
std::optional<MessageId> decode_message_id(std::uint32_t can_id);

struct TailByte {
  bool start_of_transfer = false;
  bool end_of_transfer = false;
  bool toggle = false;
  std::uint8_t transfer_id = 0;  // 5 bits
};
constexpr std::uint8_t encode_tail(const TailByte& t) {
  return static_cast<std::uint8_t>((t.start_of_transfer ? 0x80 : 0) | (t.end_of_transfer ? 0x40 : 0) |
                                   (t.toggle ? 0x20 : 0) | (t.transfer_id & 0x1F));
}
constexpr TailByte decode_tail(std::uint8_t b) {
  return TailByte{(b & 0x80) != 0, (b & 0x40) != 0, (b & 0x20) != 0, static_cast<std::uint8_t>(b & 0x1F)};
}

// CRC-16-CCITT-FALSE (poly 0x1021, no reflection, no final xor) continued from `crc`.
std::uint16_t crc16_add(std::uint16_t crc, std::span<const std::uint8_t> bytes);
// The multi-frame transfer CRC: from 0xFFFF over the signature (8 bytes LE), then the payload.
std::uint16_t transfer_crc(std::uint64_t signature, std::span<const std::uint8_t> payload);

using Payload = core::StaticVector<std::uint8_t, kMaxTransferPayload>;

struct Transfer {
  MessageId id;
  std::uint8_t transfer_id = 0;
  core::Timestamp time;  // receive time of the first frame
  Payload payload;
};

// Splits a message transfer into frames written to `out` (receive times left at zero). Returns the
// number of frames, or 0 when `out` is too small or the payload is larger than kMaxTransferPayload.
std::size_t encode_transfer(const MessageId& id, std::uint8_t transfer_id, std::uint64_t signature,
                            std::span<const std::uint8_t> payload, std::span<hal::CanFrame> out);
// Frames a payload of `payload_bytes` needs.
constexpr std::size_t frames_for_payload(std::size_t payload_bytes) {
  return payload_bytes <= 7 ? 1 : (payload_bytes + 2 + 6) / 7;
}

enum class RxOutcome : std::uint8_t {
  in_progress,   // frame accepted, transfer not finished
  complete,      // `out` holds a finished transfer
  not_message,   // not a DroneCAN message frame (standard id, remote, empty, service, anonymous)
  missed_start,  // continuation without a transfer in progress (e.g. its first frame was lost)
  timed_out,     // continuation of a transfer that started more than kTransferTimeout ago
  wrong_transfer_id,  // continuation with another transfer id; the transfer in progress is dropped
  toggle_error,  // a frame was lost or repeated inside the transfer; the transfer is dropped
  crc_error,
  too_long,
  malformed,     // first frame of a multi-frame transfer without room for the CRC
  no_slot,       // more concurrent transfers than slots
};

struct ReassemblerCounters {
  std::uint64_t completed = 0;
  std::uint64_t not_message = 0;
  std::uint64_t missed_start = 0;
  std::uint64_t transfer_id_errors = 0;
  std::uint64_t transfer_id_gaps = 0;  // a new transfer's id skipped ahead: whole transfers were lost
  std::uint64_t toggle_errors = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t too_long = 0;
  std::uint64_t malformed = 0;
  std::uint64_t no_slot = 0;
  std::uint64_t timeouts = 0;     // transfers abandoned after kTransferTimeout
  std::uint64_t interrupted = 0;  // transfers abandoned because the sender started a new one
};

// Reassembles transfers keyed by (source node, data type id) in kSlots fixed slots. One frame in,
// at most one transfer out; no allocation.
class Reassembler {
 public:
  static constexpr std::size_t kSlots = 8;

  // `signature` is the data type's (the caller knows the type from the id). `out` is written only
  // when the result is `complete`.
  RxOutcome accept(const hal::CanFrame& frame, std::uint64_t signature, Transfer& out);
  // Abandons transfers in progress that started more than kTransferTimeout before `now`.
  void expire(core::Timestamp now);
  const ReassemblerCounters& counters() const { return counters_; }

 private:
  struct Slot {
    bool used = false;
    bool in_progress = false;
    bool seen = false;  // a transfer was started before, so transfer_id gaps can be judged
    std::uint8_t source_node = 0;
    std::uint16_t data_type_id = 0;
    std::uint8_t transfer_id = 0;
    bool next_toggle = false;
    core::Timestamp started;   // first frame of the transfer in progress or of the last completed one
    std::uint16_t expected_crc = 0;
    Transfer transfer;
  };
  Slot* find_or_claim(const MessageId& id, core::Timestamp now);
  RxOutcome count(RxOutcome r);

  std::array<Slot, kSlots> slots_{};
  ReassemblerCounters counters_;
};

}  // namespace strata::drivers::gimbal

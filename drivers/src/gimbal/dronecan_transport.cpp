#include "strata/drivers/gimbal/dronecan_transport.hpp"

#include <algorithm>

namespace strata::drivers::gimbal {

std::optional<MessageId> decode_message_id(std::uint32_t can_id) {
  if (can_id > 0x1FFFFFFFu) return std::nullopt;
  if ((can_id & 0x80u) != 0) return std::nullopt;  // service frame
  const auto source = static_cast<std::uint8_t>(can_id & 0x7Fu);
  if (source == 0) return std::nullopt;  // anonymous: the data type id field holds a discriminator
  return MessageId{static_cast<std::uint8_t>((can_id >> 24) & 0x1Fu), static_cast<std::uint16_t>((can_id >> 8) & 0xFFFFu),
                   source};
}

std::uint16_t crc16_add(std::uint16_t crc, std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ (b << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021u) : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::uint16_t transfer_crc(std::uint64_t signature, std::span<const std::uint8_t> payload) {
  std::array<std::uint8_t, 8> sig{};
  for (std::size_t i = 0; i < sig.size(); ++i) sig[i] = static_cast<std::uint8_t>(signature >> (8 * i));
  return crc16_add(crc16_add(0xFFFFu, sig), payload);
}

std::size_t encode_transfer(const MessageId& id, std::uint8_t transfer_id, std::uint64_t signature,
                            std::span<const std::uint8_t> payload, std::span<hal::CanFrame> out) {
  if (payload.size() > kMaxTransferPayload) return 0;
  const std::size_t frames = frames_for_payload(payload.size());
  if (out.size() < frames) return 0;
  const std::uint32_t can_id = encode_message_id(id);
  const auto tid = static_cast<std::uint8_t>(transfer_id & 0x1F);
  if (frames == 1) {
    hal::CanFrame& f = out[0];
    f = hal::CanFrame{};
    f.id = can_id;
    std::copy(payload.begin(), payload.end(), f.data.begin());
    f.data[payload.size()] = encode_tail({true, true, false, tid});
    f.dlc = static_cast<std::uint8_t>(payload.size() + 1);
    return 1;
  }
  // The CRC goes first, little-endian, and then the payload, 7 bytes per frame.
  std::array<std::uint8_t, kMaxTransferPayload + 2> stream{};
  const std::uint16_t crc = transfer_crc(signature, payload);
  stream[0] = static_cast<std::uint8_t>(crc & 0xFF);
  stream[1] = static_cast<std::uint8_t>(crc >> 8);
  std::copy(payload.begin(), payload.end(), stream.begin() + 2);
  const std::size_t total = payload.size() + 2;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < frames; ++i) {
    hal::CanFrame& f = out[i];
    f = hal::CanFrame{};
    f.id = can_id;
    const std::size_t n = std::min<std::size_t>(7, total - offset);
    std::copy_n(stream.begin() + static_cast<std::ptrdiff_t>(offset), n, f.data.begin());
    offset += n;
    f.data[n] = encode_tail({i == 0, i + 1 == frames, (i % 2) == 1, tid});
    f.dlc = static_cast<std::uint8_t>(n + 1);
  }
  return frames;
}

RxOutcome Reassembler::count(RxOutcome r) {
  switch (r) {
    case RxOutcome::in_progress: break;
    case RxOutcome::complete: ++counters_.completed; break;
    case RxOutcome::not_message: ++counters_.not_message; break;
    case RxOutcome::missed_start: ++counters_.missed_start; break;
    case RxOutcome::timed_out: ++counters_.timeouts; break;
    case RxOutcome::wrong_transfer_id: ++counters_.transfer_id_errors; break;
    case RxOutcome::toggle_error: ++counters_.toggle_errors; break;
    case RxOutcome::crc_error: ++counters_.crc_errors; break;
    case RxOutcome::too_long: ++counters_.too_long; break;
    case RxOutcome::malformed: ++counters_.malformed; break;
    case RxOutcome::no_slot: ++counters_.no_slot; break;
  }
  return r;
}

Reassembler::Slot* Reassembler::find_or_claim(const MessageId& id, core::Timestamp now) {
  Slot* idle = nullptr;
  for (Slot& s : slots_) {
    if (s.used && s.source_node == id.source_node && s.data_type_id == id.data_type_id) return &s;
  }
  for (Slot& s : slots_) {
    if (!s.used) {
      idle = &s;
      break;
    }
    // Otherwise reuse the slot idle the longest, or one whose transfer has timed out.
    const bool reusable = !s.in_progress || now - s.started > kTransferTimeout;
    if (reusable && (idle == nullptr || s.started < idle->started)) idle = &s;
  }
  if (idle == nullptr) return nullptr;
  *idle = Slot{};
  idle->used = true;
  idle->source_node = id.source_node;
  idle->data_type_id = id.data_type_id;
  return idle;
}

RxOutcome Reassembler::accept(const hal::CanFrame& frame, std::uint64_t signature, Transfer& out) {
  if (!frame.extended || frame.remote || frame.dlc == 0 || frame.dlc > 8) return count(RxOutcome::not_message);
  const std::optional<MessageId> id = decode_message_id(frame.id);
  if (!id) return count(RxOutcome::not_message);
  const TailByte tail = decode_tail(frame.data[frame.dlc - 1u]);
  const std::span<const std::uint8_t> data(frame.data.data(), frame.dlc - 1u);

  if (tail.start_of_transfer) {
    Slot* slot = find_or_claim(*id, frame.time);
    if (slot == nullptr) return count(RxOutcome::no_slot);
    if (slot->in_progress) ++counters_.interrupted;
    if (slot->seen && tail.transfer_id != ((slot->transfer_id + 1) & 0x1F)) ++counters_.transfer_id_gaps;
    slot->seen = true;
    slot->in_progress = false;
    slot->transfer_id = tail.transfer_id;
    slot->started = frame.time;
    if (tail.toggle) return count(RxOutcome::toggle_error);
    Transfer& t = slot->transfer;
    t.id = *id;
    t.transfer_id = tail.transfer_id;
    t.time = frame.time;
    t.payload.clear();
    if (tail.end_of_transfer) {  // single frame: no CRC
      for (const std::uint8_t b : data) (void)t.payload.push_back(b);
      out = t;
      return count(RxOutcome::complete);
    }
    if (data.size() < 2) return count(RxOutcome::malformed);
    slot->expected_crc = static_cast<std::uint16_t>(data[0] | (data[1] << 8));
    for (const std::uint8_t b : data.subspan(2)) (void)t.payload.push_back(b);
    slot->next_toggle = true;
    slot->in_progress = true;
    return count(RxOutcome::in_progress);
  }

  Slot* slot = nullptr;
  for (Slot& s : slots_) {
    if (s.used && s.source_node == id->source_node && s.data_type_id == id->data_type_id) slot = &s;
  }
  if (slot == nullptr || !slot->in_progress) return count(RxOutcome::missed_start);
  if (frame.time - slot->started > kTransferTimeout) {
    slot->in_progress = false;
    return count(RxOutcome::timed_out);
  }
  if (tail.transfer_id != slot->transfer_id) {
    slot->in_progress = false;
    return count(RxOutcome::wrong_transfer_id);
  }
  if (tail.toggle != slot->next_toggle) {
    slot->in_progress = false;
    return count(RxOutcome::toggle_error);
  }
  Transfer& t = slot->transfer;
  if (t.payload.size() + data.size() > Payload::capacity()) {
    slot->in_progress = false;
    return count(RxOutcome::too_long);
  }
  for (const std::uint8_t b : data) (void)t.payload.push_back(b);
  slot->next_toggle = !slot->next_toggle;
  if (!tail.end_of_transfer) return count(RxOutcome::in_progress);
  slot->in_progress = false;
  if (transfer_crc(signature, t.payload.span()) != slot->expected_crc) return count(RxOutcome::crc_error);
  out = t;
  return count(RxOutcome::complete);
}

void Reassembler::expire(core::Timestamp now) {
  for (Slot& s : slots_) {
    if (s.in_progress && now - s.started > kTransferTimeout) {
      s.in_progress = false;
      ++counters_.timeouts;
    }
  }
}

}  // namespace strata::drivers::gimbal

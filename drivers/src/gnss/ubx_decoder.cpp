#include "strata/drivers/gnss/ubx_decoder.hpp"

#include <cstring>

#include "strata/drivers/gnss/ubx_protocol.hpp"

namespace strata::drivers::gnss {

void UbxDecoder::reset() {
  state_ = State::sync1;
  filled_ = 0;
  frame_bytes_ = 0;
  replay_pos_ = replay_len_ = 0;
}

void UbxDecoder::feed(std::span<const std::uint8_t> bytes, UbxFrameSink& sink) {
  for (const std::uint8_t b : bytes) {
    consume(b, sink);
    while (replay_pos_ < replay_len_) consume(replay_[replay_pos_++], sink);
  }
}

void UbxDecoder::rescan_stored() {
  counters_.discarded_bytes += 2;  // the sync pattern that began the failed frame
  const std::size_t remaining = replay_len_ - replay_pos_;
  std::memmove(replay_.data() + filled_, replay_.data() + replay_pos_, remaining);
  std::memcpy(replay_.data(), frame_.data(), filled_);
  replay_pos_ = 0;
  replay_len_ = filled_ + remaining;
  state_ = State::sync1;
  filled_ = 0;
  frame_bytes_ = 0;
}

void UbxDecoder::consume(std::uint8_t byte, UbxFrameSink& sink) {
  switch (state_) {
    case State::sync1:
      if (byte == kUbxSync1) {
        state_ = State::sync2;
      } else {
        ++counters_.discarded_bytes;
      }
      return;
    case State::sync2:
      if (byte == kUbxSync2) {
        state_ = State::body;
        filled_ = 0;
        frame_bytes_ = 0;
      } else if (byte == kUbxSync1) {
        ++counters_.discarded_bytes;  // the earlier B5 was noise; this one may start a frame
      } else {
        counters_.discarded_bytes += 2;
        state_ = State::sync1;
      }
      return;
    case State::body:
      break;
  }
  frame_[filled_++] = byte;
  if (filled_ == 4) {
    const std::size_t length = static_cast<std::size_t>(frame_[2] | (frame_[3] << 8));
    if (length > kMaxPayloadBytes) {
      ++counters_.oversize_frames;
      rescan_stored();
      return;
    }
    frame_bytes_ = 4 + length + 2;
  }
  if (frame_bytes_ == 0 || filled_ < frame_bytes_) return;

  const std::size_t length = frame_bytes_ - 6;
  const UbxChecksum ck = ubx_checksum(std::span<const std::uint8_t>(frame_.data(), 4 + length));
  if (ck.a != frame_[4 + length] || ck.b != frame_[5 + length]) {
    ++counters_.checksum_errors;
    rescan_stored();
    return;
  }
  ++counters_.frames;
  sink.on_frame(UbxFrame{frame_[0], frame_[1], std::span<const std::uint8_t>(frame_.data() + 4, length)});
  state_ = State::sync1;
  filled_ = 0;
  frame_bytes_ = 0;
}

}  // namespace strata::drivers::gnss

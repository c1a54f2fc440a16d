#pragma once
// Streaming RPLIDAR decoder: fed arbitrary byte chunks, it hunts for the A5 5A descriptor (counting
// the garbage it skips), hands single answers to the listener, and decodes measurement streams:
// standard nodes (0x81), legacy express capsules (0x82) and dense capsules (0x85). Ultra capsules
// (0x84) are recognised but not decoded (counted as unsupported). No allocation: fixed buffers only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/drivers/rplidar/protocol.hpp"

namespace strata::drivers::rplidar {

struct Sample {
  float angle_deg = 0;    // [0, 360), clockwise seen from above as the device reports it
  float distance_mm = 0;  // 0 = no return
  std::uint8_t quality = 0;
  bool start_of_revolution = false;
};

struct DecoderCounters {
  std::uint64_t answers = 0;             // single answers delivered
  std::uint64_t samples = 0;             // measurement samples delivered
  std::uint64_t checksum_errors = 0;     // capsules whose XOR checksum failed
  std::uint64_t check_bit_errors = 0;    // standard nodes whose S/!S or C bit failed
  std::uint64_t bad_angles = 0;          // standard nodes with an angle of 360° or more (dropped)
  std::uint64_t resyncs = 0;             // times record alignment was lost and hunted for again
  std::uint64_t discarded_bytes = 0;     // bytes skipped while hunting
  std::uint64_t unsupported = 0;         // descriptors of answers this decoder does not decode
};

class DecoderListener {
 public:
  virtual ~DecoderListener() = default;
  // A single (non-loop) answer; payload is valid during the call only.
  virtual void on_answer(const Descriptor& descriptor, std::span<const std::uint8_t> payload) = 0;
  // The descriptor of a measurement stream that starts now.
  virtual void on_stream(const Descriptor& descriptor) = 0;
  virtual void on_sample(const Sample& sample) = 0;
};

class Decoder {
 public:
  explicit Decoder(DecoderListener& listener) : listener_(listener) {}
  // Forgets any partial answer and hunts for a descriptor (call after sending a new request).
  void reset();
  void feed(std::span<const std::uint8_t> bytes);
  const DecoderCounters& counters() const { return counters_; }
  bool streaming() const { return state_ == State::records; }
  std::uint8_t stream_type() const { return descriptor_.type; }

  static constexpr std::size_t kNodeBytes = 5;
  static constexpr std::size_t kCapsuleBytes = 84;
  static constexpr std::size_t kMaxAnswerBytes = 256;

 private:
  enum class State : std::uint8_t { sync1, sync2, header, answer, skip, records, unsupported };
  void on_descriptor();
  void push_record_byte(std::uint8_t b);
  bool prefix_ok(std::size_t pos, std::uint8_t b) const;
  void finish_record();
  void decode_node();
  void decode_capsule();
  void emit_express(const std::uint8_t* prev, std::uint16_t next_start_q6);
  void emit_dense(const std::uint8_t* prev, std::uint16_t next_start_q6);
  void discard(std::size_t n);

  DecoderListener& listener_;
  State state_ = State::sync1;
  Descriptor descriptor_{};
  std::array<std::uint8_t, kMaxAnswerBytes> buf_{};
  std::size_t len_ = 0;
  std::size_t record_bytes_ = 0;
  std::uint64_t skip_left_ = 0;
  bool in_sync_ = false;
  std::array<std::uint8_t, kCapsuleBytes> prev_capsule_{};
  bool prev_valid_ = false;
  DecoderCounters counters_;
};

}  // namespace strata::drivers::rplidar

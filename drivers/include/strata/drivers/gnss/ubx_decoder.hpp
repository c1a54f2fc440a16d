#pragma once
// Streaming UBX frame decoder: fed any chunks of bytes, finds frames by their sync bytes, checks
// length and checksum, and hands whole frames to a sink. After garbage or a bad frame it resumes at
// the next sync pattern, so one corrupt byte costs at most the frame it hit. Allocation-free.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace strata::drivers::gnss {

struct UbxFrame {
  std::uint8_t message_class = 0;
  std::uint8_t id = 0;
  std::span<const std::uint8_t> payload;  // valid only during the sink call
};

class UbxFrameSink {
 public:
  virtual ~UbxFrameSink() = default;
  virtual void on_frame(const UbxFrame& frame) = 0;
};

struct UbxDecoderCounters {
  std::uint64_t frames = 0;
  std::uint64_t checksum_errors = 0;
  std::uint64_t oversize_frames = 0;  // declared length beyond kMaxPayloadBytes
  std::uint64_t discarded_bytes = 0;  // bytes skipped while hunting for a sync pattern
};

class UbxDecoder {
 public:
  // Larger than any message Strata reads (NAV-PVT is 92); MON-VER and similar fit too.
  static constexpr std::size_t kMaxPayloadBytes = 1024;

  void feed(std::span<const std::uint8_t> bytes, UbxFrameSink& sink);
  void reset();
  const UbxDecoderCounters& counters() const { return counters_; }

 private:
  static constexpr std::size_t kMaxStoredBytes = 4 + kMaxPayloadBytes + 2;  // class..checksum
  enum class State : std::uint8_t { sync1, sync2, body };
  void consume(std::uint8_t byte, UbxFrameSink& sink);
  // A frame failed: the bytes after its (false) sync pattern may hold a real frame, so they are
  // scanned again before any new input.
  void rescan_stored();

  State state_ = State::sync1;
  std::array<std::uint8_t, kMaxStoredBytes> frame_{};
  std::size_t filled_ = 0;
  std::size_t frame_bytes_ = 0;  // stored bytes the frame needs, known once the length is read
  // Bytes waiting to be scanned again; never more than one frame's worth (each failure drops the two
  // sync bytes, so the total only shrinks).
  std::array<std::uint8_t, kMaxStoredBytes> replay_{};
  std::size_t replay_pos_ = 0;
  std::size_t replay_len_ = 0;
  UbxDecoderCounters counters_;
};

}  // namespace strata::drivers::gnss

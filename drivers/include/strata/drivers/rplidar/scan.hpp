#pragma once
// One 360° revolution of timestamped samples in fixed storage, and the rule that times each sample:
// the host saw the last byte of a chunk at `arrival`; the last sample of the chunk was measured one
// transport latency (plus any decode latency, e.g. the capsule the express format waits for) before
// that, and each earlier sample one sample duration before the next.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/time.hpp"
#include "strata/drivers/rplidar/decoder.hpp"

namespace strata::drivers::rplidar {

inline constexpr std::size_t kMaxPointsPerRevolution = 2048;

struct ScanPoint {
  core::Timestamp time{};
  float angle_deg = 0;
  float distance_mm = 0;  // 0 = no return
  std::uint8_t quality = 0;
};

// Trivially copyable, so a queue of them moves without allocation or exceptions.
struct Revolution {
  std::uint64_t sequence = 0;
  std::uint16_t count = 0;
  bool truncated = false;  // filled up before the next start flag came
  std::array<ScanPoint, kMaxPointsPerRevolution> points{};

  std::span<const ScanPoint> view() const { return {points.data(), count}; }
};

// Time of sample `index` of `count` samples decoded from a chunk that arrived at `arrival`.
inline core::Timestamp sample_time(core::Timestamp arrival, std::size_t index, std::size_t count,
                                   core::Duration per_sample, core::Duration latency) {
  const auto samples_after = static_cast<std::int64_t>(count - 1 - index);
  return arrival - latency - per_sample * samples_after;
}

// Collects samples; a start flag closes the revolution in progress and hands it to `publish`. The
// partial revolution before the first start flag is dropped (it does not cover 360°).
class RevolutionBuilder {
 public:
  template <typename Publish>
  void add(const Sample& s, core::Timestamp time, Publish&& publish) {
    if (s.start_of_revolution) {
      if (started_ && current_.count > 0) {
        current_.sequence = next_sequence_++;
        publish(static_cast<const Revolution&>(current_));
      }
      started_ = true;
      current_.count = 0;
      current_.truncated = false;
    }
    if (!started_) return;
    if (current_.count == kMaxPointsPerRevolution) {
      current_.truncated = true;
      return;
    }
    current_.points[current_.count++] = ScanPoint{time, s.angle_deg, s.distance_mm, s.quality};
  }
  // After a restart the samples in progress no longer form one revolution.
  void reset() {
    started_ = false;
    current_.count = 0;
    current_.truncated = false;
  }

 private:
  Revolution current_;
  bool started_ = false;
  std::uint64_t next_sequence_ = 0;
};

}  // namespace strata::drivers::rplidar

#pragma once
// The parts of V4L2 capture that need no device: packing a driver buffer into a pool buffer, and
// extending the driver's 32-bit frame counter.
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/hal/video_source.hpp"

namespace strata::hal::linux_backend {

// Copies the frame in `source` (the bytes the driver filled, rows bytes_per_line apart) into
// `destination` with rows packed back to back, at most format.frame_bytes() and at most
// destination.size() bytes. Returns the bytes written; a short driver buffer gives a short frame.
std::size_t copy_packed_frame(std::span<const std::byte> source, std::size_t bytes_per_line, const VideoFormat& format,
                              std::span<std::byte> destination);

// v4l2_buffer.sequence wraps after 2^32 frames (about 4.5 years at 30 fps, sooner on drivers that
// start it high); this keeps a monotonic 64-bit count.
class FrameSequence {
 public:
  std::uint64_t extend(std::uint32_t sequence) {
    if (started_ && sequence < last_) high_ += std::uint64_t{1} << 32;
    started_ = true;
    last_ = sequence;
    return high_ | sequence;
  }

 private:
  bool started_ = false;
  std::uint32_t last_ = 0;
  std::uint64_t high_ = 0;
};

}  // namespace strata::hal::linux_backend

#pragma once
// Camera frames, each copied into a preallocated pool buffer with its capture time.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "strata/core/buffer_pool.hpp"
#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::hal {

constexpr std::uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(a)) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b)) << 8) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(c)) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(d)) << 24);
}

struct VideoFormat {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t pixel_format = fourcc('Y', 'U', 'Y', 'V');
  std::uint32_t fps = 30;
  std::size_t frame_bytes() const;  // for the packed formats Strata uses (GREY, YUYV, RGB3, Z16)
};

struct VideoConfig {
  std::string device_path;  // e.g. /dev/video0
  VideoFormat format;
};

struct VideoFrame {
  core::BufferHandle buffer;  // owned by the caller's pool; release it when done
  std::size_t bytes = 0;
  core::Timestamp capture_time;
  std::uint64_t sequence = 0;  // gaps mean frames were lost
  VideoFormat format;
};

class VideoSource {
 public:
  virtual ~VideoSource() = default;
  virtual std::string_view name() const = 0;
  // The format actually negotiated with the device.
  virtual const VideoFormat& format() const = 0;
  // Waits up to `timeout` for the next frame and copies it into a buffer from `pool`; true when a frame
  // was delivered. A full pool drops the frame and counts it.
  virtual core::Result<bool> grab(VideoFrame& out, core::BufferPool& pool, core::Duration timeout) = 0;
  virtual std::uint64_t dropped_frames() const = 0;
};

}  // namespace strata::hal

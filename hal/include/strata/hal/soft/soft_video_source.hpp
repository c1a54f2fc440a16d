#pragma once
// A camera emulator behind VideoSource: frames are captured at the format's rate in virtual time and
// rendered by the emulator into pool buffers. A consumer that falls behind gets the newest frame and
// the skipped ones are counted, as with a V4L2 driver whose queue is full.
#include <cstdint>
#include <span>
#include <string>

#include "strata/core/clock.hpp"
#include "strata/hal/soft/fault_injector.hpp"
#include "strata/hal/video_source.hpp"

namespace strata::hal::soft {

class VideoEmulator {
 public:
  virtual ~VideoEmulator() = default;
  virtual VideoFormat format() const = 0;
  // Renders the frame captured (mid-exposure) at `capture_time` into `pixels` (format().frame_bytes()).
  virtual void render(std::span<std::byte> pixels, core::Timestamp capture_time, std::uint64_t sequence) = 0;
};

class SoftVideoSource final : public VideoSource {
 public:
  // latency: from capture to the frame being available to the host (readout and transfer).
  SoftVideoSource(std::string name, const core::Clock& clock, VideoEmulator& camera, core::Duration latency,
                  const FaultPlan& faults = {});
  std::string_view name() const override { return name_; }
  const VideoFormat& format() const override { return format_; }
  core::Result<bool> grab(VideoFrame& out, core::BufferPool& pool, core::Duration timeout) override;
  std::uint64_t dropped_frames() const override { return dropped_; }
  const FaultCounters& fault_counters() const { return faults_.counters(); }

 private:
  core::Timestamp capture_time(std::uint64_t sequence) const;

  std::string name_;
  const core::Clock& clock_;
  VideoEmulator& camera_;
  VideoFormat format_;
  core::Duration latency_;
  FaultInjector faults_;
  core::Timestamp start_;
  std::uint64_t next_sequence_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace strata::hal::soft

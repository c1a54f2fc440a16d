#include "strata/hal/soft/soft_video_source.hpp"

namespace strata::hal::soft {

SoftVideoSource::SoftVideoSource(std::string name, const core::Clock& clock, VideoEmulator& camera,
                                 core::Duration latency, const FaultPlan& faults)
    : name_(std::move(name)),
      clock_(clock),
      camera_(camera),
      format_(camera.format()),
      latency_(latency),
      faults_(faults),
      start_(clock.now()) {}

core::Timestamp SoftVideoSource::capture_time(std::uint64_t sequence) const {
  const std::uint32_t fps = format_.fps == 0 ? 1 : format_.fps;
  return start_ + core::Duration::nanoseconds(static_cast<std::int64_t>(sequence) * 1'000'000'000LL / fps);
}

core::Result<bool> SoftVideoSource::grab(VideoFrame& out, core::BufferPool& pool, core::Duration /*timeout*/) {
  const core::Timestamp now = clock_.now();
  if (faults_.unplugged(now)) {
    faults_.count_unplugged();
    return core::Status{core::ErrorCode::device_gone, "camera unplugged"};
  }
  // The newest frame available by now; older unread ones were overwritten in the driver's queue.
  std::uint64_t newest = next_sequence_;
  if (faults_.delivery_time(capture_time(newest) + latency_) > now) return false;
  while (faults_.delivery_time(capture_time(newest + 1) + latency_) <= now) ++newest;
  dropped_ += newest - next_sequence_;
  next_sequence_ = newest + 1;

  if (!faults_.pass(nullptr, 0)) {  // a frame lost in transfer
    ++dropped_;
    return false;
  }
  const core::BufferHandle handle = pool.acquire();
  if (!handle.valid()) {
    ++dropped_;
    return false;
  }
  const std::span<std::byte> pixels = pool.data(handle);
  const std::size_t bytes = format_.frame_bytes();
  if (pixels.size() < bytes) {
    (void)pool.release(handle);
    ++dropped_;
    return core::Status{core::ErrorCode::capacity_exceeded, "pool buffers smaller than a frame"};
  }
  camera_.render(pixels.first(bytes), capture_time(newest), newest);
  out = VideoFrame{handle, bytes, capture_time(newest), newest, format_};
  return true;
}

}  // namespace strata::hal::soft

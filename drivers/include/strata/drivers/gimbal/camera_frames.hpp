#pragma once
// Pairs the gimbal camera's frames with the gimbal attitude at each frame's capture time. Each step
// grabs the frames that have arrived into a small pending ring and publishes every frame whose
// capture time the gimbal driver can interpolate; a frame waits for the Status after it for at most
// `max_wait`, and is released and counted when no attitude can be had (gimbal silent, gap in the
// samples). Run it on the thread that steps the GimbalDriver (attitude_at() is not thread-safe); the
// consumer of frames() releases each buffer to the pool.
#include <atomic>
#include <cstdint>
#include <string>

#include "strata/core/buffer_pool.hpp"
#include "strata/core/ring_buffer.hpp"
#include "strata/core/spsc_queue.hpp"
#include "strata/core/task.hpp"
#include "strata/drivers/gimbal/gimbal_driver.hpp"
#include "strata/hal/video_source.hpp"

namespace strata::drivers::gimbal {

struct GimbalCameraFrame {
  hal::VideoFrame frame;
  Quaternion q_body_camera;  // gimbal attitude (camera in body) at frame.capture_time
};

struct CameraFrameStats {
  std::uint64_t paired = 0;          // frames published with their attitude
  std::uint64_t without_attitude = 0;  // frames released because no attitude covered them
  std::uint64_t queue_drops = 0;     // frames released because the consumer fell behind
  std::uint64_t grab_errors = 0;
};

class GimbalCameraFrames final : public core::Task {
 public:
  static constexpr std::size_t kPendingFrames = 4;
  static constexpr std::size_t kQueueCapacity = 8;
  using Queue = core::SpscQueue<GimbalCameraFrame, kQueueCapacity>;

  GimbalCameraFrames(std::string name, hal::VideoSource& camera, core::BufferPool& pool, const GimbalDriver& gimbal,
                     core::Duration max_wait = core::Duration::milliseconds(200));

  std::string_view name() const override { return name_; }
  void step(core::Timestamp now) override;
  Queue& frames() { return queue_; }
  // Safe to call from any thread.
  CameraFrameStats stats() const;

 private:
  void release(const hal::VideoFrame& f);

  std::string name_;
  hal::VideoSource& camera_;
  core::BufferPool& pool_;
  const GimbalDriver& gimbal_;
  core::Duration max_wait_;
  core::RingBuffer<hal::VideoFrame, kPendingFrames> pending_;
  Queue queue_;
  std::atomic<std::uint64_t> paired_{0}, without_attitude_{0}, queue_drops_{0}, grab_errors_{0};
};

}  // namespace strata::drivers::gimbal

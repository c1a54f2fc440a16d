#include "strata/drivers/gimbal/camera_frames.hpp"

namespace strata::drivers::gimbal {

namespace {
void bump(std::atomic<std::uint64_t>& a) { a.store(a.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }
}  // namespace

GimbalCameraFrames::GimbalCameraFrames(std::string name, hal::VideoSource& camera, core::BufferPool& pool,
                                       const GimbalDriver& gimbal, core::Duration max_wait)
    : name_(std::move(name)), camera_(camera), pool_(pool), gimbal_(gimbal), max_wait_(max_wait) {}

void GimbalCameraFrames::release(const hal::VideoFrame& f) { (void)pool_.release(f.buffer); }

void GimbalCameraFrames::step(core::Timestamp now) {
  // While the ring is full the camera keeps the newest frame and counts the skipped ones.
  while (!pending_.full()) {
    hal::VideoFrame f;
    const core::Result<bool> got = camera_.grab(f, pool_, core::Duration{});
    if (!got.ok()) {
      bump(grab_errors_);
      break;
    }
    if (!got.value()) break;
    pending_.push(f);
  }
  while (!pending_.empty()) {
    const hal::VideoFrame& f = pending_.oldest();
    const core::Result<Quaternion> q = gimbal_.attitude_at(f.capture_time);
    if (!q.ok()) {
      const auto& samples = gimbal_.samples();
      // Not yet covered: wait for the next Status, unless the frame is already too old for one.
      const bool may_come = (samples.empty() || f.capture_time > samples.newest().time) && now - f.capture_time <= max_wait_;
      if (may_come) break;
      release(f);
      bump(without_attitude_);
    } else if (queue_.try_push(GimbalCameraFrame{f, q.value()})) {
      bump(paired_);
    } else {
      release(f);
      bump(queue_drops_);
    }
    hal::VideoFrame done;
    (void)pending_.pop_oldest(done);
  }
}

CameraFrameStats GimbalCameraFrames::stats() const {
  CameraFrameStats s;
  s.paired = paired_.load(std::memory_order_relaxed);
  s.without_attitude = without_attitude_.load(std::memory_order_relaxed);
  s.queue_drops = queue_drops_.load(std::memory_order_relaxed);
  s.grab_errors = grab_errors_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace strata::drivers::gimbal

#pragma once
// The last few seconds of the vehicle's pose, so that each sensor sample gets the pose at its own
// capture time: samples reach the mapper tens of milliseconds late (a depth frame's transfer, a lidar
// revolution's length), and at 16 m/s every 10 ms is 16 cm. Position is interpolated linearly and
// attitude by slerp between the two poses around the time; nothing is extrapolated.
#include "strata/apps/pose_feed.hpp"
#include "strata/core/ring_buffer.hpp"

namespace strata::apps {

enum class PoseLookup : std::uint8_t {
  ok,
  not_yet,   // newer than the newest pose: wait for the pose source
  too_old,   // older than the history holds (or than the first pose)
  gap,       // the two poses around it are further apart than max_gap (the source stalled)
};

class PoseHistory {
 public:
  static constexpr std::size_t kCapacity = 512;  // 5 s at 100 Hz, 10 s at 50 Hz

  explicit PoseHistory(core::Duration max_gap = core::Duration::milliseconds(200)) : max_gap_(max_gap) {}

  // Poses must come in time order; an older or equal one is refused and counted.
  void add(const TimedPose& pose);
  PoseLookup at(core::Timestamp t, Eigen::Isometry3d& T_world_body) const;

  bool empty() const { return poses_.empty(); }
  const TimedPose& newest() const { return poses_.newest(); }
  std::uint64_t out_of_order() const { return out_of_order_; }

 private:
  core::RingBuffer<TimedPose, kCapacity> poses_;
  core::Duration max_gap_;
  std::uint64_t out_of_order_ = 0;
};

}  // namespace strata::apps

#pragma once
// The vehicle's pose as the mapper takes it: T_world_body (world: the local ENU frame at the
// navigation origin; body: x forward, y left, z up) at a time on the host clock. One producer (the
// navigation, or in simulation the truth) hands poses to the mapper through a lock-free queue.
#include <Eigen/Geometry>

#include "strata/core/spsc_queue.hpp"
#include "strata/core/time.hpp"

namespace strata::apps {

struct TimedPose {
  core::Timestamp t{};
  Eigen::Vector3d p_world_body_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
};

// 1.3 s of poses at 100 Hz: the mapper drains it every 20 ms.
using PoseQueue = core::SpscQueue<TimedPose, 128>;

}  // namespace strata::apps

#include "strata/apps/mapping/pose_history.hpp"

namespace strata::apps {

void PoseHistory::add(const TimedPose& pose) {
  if (!poses_.empty() && pose.t <= poses_.newest().t) {
    ++out_of_order_;
    return;
  }
  poses_.push(pose);
}

PoseLookup PoseHistory::at(core::Timestamp t, Eigen::Isometry3d& T_world_body) const {
  if (poses_.empty() || t > poses_.newest().t) return PoseLookup::not_yet;
  if (t < poses_.oldest().t) return PoseLookup::too_old;
  // The first pose after t, by bisection over the ring (oldest first).
  std::size_t lo = 0, hi = poses_.size() - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (poses_[mid].t < t) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  const TimedPose& b = poses_[lo];
  const TimedPose& a = lo > 0 ? poses_[lo - 1] : b;
  if (b.t - a.t > max_gap_) return PoseLookup::gap;
  const double span_s = (b.t - a.t).to_seconds();
  const double f = span_s > 0.0 ? (t - a.t).to_seconds() / span_s : 0.0;
  T_world_body.setIdentity();
  T_world_body.translation() = a.p_world_body_m + f * (b.p_world_body_m - a.p_world_body_m);
  T_world_body.linear() = a.q_world_body.slerp(f, b.q_world_body).toRotationMatrix();
  return PoseLookup::ok;
}

}  // namespace strata::apps

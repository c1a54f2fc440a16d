#include "strata/apps/navigation/imu_combiner.hpp"

namespace strata::apps {

void ImuCombiner::add_gyro(core::Timestamp t, const estimator::Vec3& rate_rad_s) {
  if (!gyro_.empty() && t <= gyro_.newest().t) {
    ++counters_.out_of_order;
    return;
  }
  gyro_.push({t, rate_rad_s});
}

void ImuCombiner::add_accel(core::Timestamp t, const estimator::Vec3& specific_force_m_s2) {
  if (!accel_.empty() && t <= accel_.newest().t) {
    ++counters_.out_of_order;
    return;
  }
  if (accel_.full()) ++counters_.accel_dropped;  // push drops the oldest
  accel_.push({t, specific_force_m_s2});
}

bool ImuCombiner::gyro_at(core::Timestamp t, estimator::Vec3& rate) const {
  if (gyro_.empty() || gyro_.newest().t < t) return false;  // not yet covered
  if (t <= gyro_[0].t) {
    rate = gyro_[0].v;  // before the oldest kept: the nearest
    return true;
  }
  for (std::size_t i = 1; i < gyro_.size(); ++i) {
    const Timed& a = gyro_[i - 1];
    const Timed& b = gyro_[i];
    if (b.t < t) continue;
    const double w = static_cast<double>((t - a.t).ns) / static_cast<double>((b.t - a.t).ns);
    rate = a.v + w * (b.v - a.v);
    return true;
  }
  return false;
}

bool ImuCombiner::pop(estimator::ImuSample& out) {
  while (!accel_.empty()) {
    estimator::Vec3 rate;
    if (!gyro_at(accel_[0].t, rate)) return false;
    Timed a;
    accel_.pop_oldest(a);
    sum_.t = a.t;
    sum_.gyro_imu_rad_s += rate;
    sum_.accel_imu_m_s2 += a.v;
    if (++summed_ < decimation_) continue;
    out.t = sum_.t;
    out.gyro_imu_rad_s = sum_.gyro_imu_rad_s / decimation_;
    out.accel_imu_m_s2 = sum_.accel_imu_m_s2 / decimation_;
    sum_ = estimator::ImuSample{};
    summed_ = 0;
    ++counters_.emitted;
    return true;
  }
  return false;
}

}  // namespace strata::apps

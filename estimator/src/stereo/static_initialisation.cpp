#include "strata/estimator/stereo/static_initialisation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "strata/estimator/ins/nominal_state.hpp"

namespace strata::estimator::stereo {

Vec3 up_in_body(const Quat& q_world_body) { return q_world_body.conjugate() * Vec3::UnitZ(); }

double tilt_error_rad(const Quat& a, const Quat& b) {
  const Vec3 ua = up_in_body(a), ub = up_in_body(b);
  return std::atan2(ua.cross(ub).norm(), ua.dot(ub));
}

GyroRestCalibrationConfig idling_rest_config(const ImuNoise& noise, double sample_rate_hz) {
  GyroRestCalibrationConfig c;
  c.noise = noise;
  c.sample_rate_hz = sample_rate_hz;
  c.window_samples = std::max(2, static_cast<int>(std::lround(sample_rate_hz)));
  c.min_windows = 3;
  c.max_std_ratio = 50.0;
  c.repeat_rad_s = 0.5 * M_PI / 180.0;
  return c;
}

core::InitResult<StaticInitialisation> initialise_static(std::span<const ImuSample> samples, core::Timestamp begin,
                                                         core::Timestamp end, double yaw_rad,
                                                         const GyroRestCalibrationConfig& config) {
  GyroRestCalibration rest(config);
  StaticInitialisation out;
  Vec3 force_sum = Vec3::Zero();
  for (const ImuSample& s : samples) {
    if (s.t < begin || s.t > end) continue;
    rest.add(s);
    force_sum += s.accel_imu_m_s2;
    ++out.samples;
  }
  if (out.samples == 0) return core::InitError{core::ErrorCode::not_found, "static initialisation: no IMU sample in the still period"};
  out.still_windows = rest.still_windows();
  out.moving_windows = rest.moving_windows();
  if (!rest.calibrated()) {
    return core::InitError{core::ErrorCode::invalid_argument,
                           "static initialisation: the IMU was not still for " + std::to_string(config.min_windows) +
                               " windows of " + std::to_string(config.window_samples) + " samples (" +
                               std::to_string(out.still_windows) + " still, " + std::to_string(out.moving_windows) +
                               " moving)"};
  }
  out.gyro_bias_rad_s = rest.offset().rate_rad_s;
  out.gyro_bias_sigma_rad_s = rest.offset().sigma_rad_s;
  out.still_s = rest.offset().still_s;
  out.mean_specific_force_m_s2 = force_sum / static_cast<double>(out.samples);
  const Vec3& f = out.mean_specific_force_m_s2;
  if (std::abs(f.norm() - kStandardGravity_m_s2) > config.max_gravity_error_m_s2) {
    return core::InitError{core::ErrorCode::invalid_argument,
                           "static initialisation: the mean specific force is " + std::to_string(f.norm()) +
                               " m/s^2, not gravity"};
  }
  // At rest the specific force is "up" in the body frame: f = R_world_body^T (0, 0, g). With Z-Y-X angles,
  // R^T z = (-sin(pitch), cos(pitch) sin(roll), cos(pitch) cos(roll)).
  out.roll_rad = std::atan2(f.y(), f.z());
  out.pitch_rad = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
  out.yaw_rad = yaw_rad;
  out.q_world_body = quat_from_euler_zyx(out.roll_rad, out.pitch_rad, yaw_rad);
  return out;
}

}  // namespace strata::estimator::stereo

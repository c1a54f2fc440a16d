#pragma once
// Initialisation of a vehicle standing still: the gravity-aligned attitude from the mean specific
// force and the gyro bias as the mean rate over the still period (GyroRestCalibration decides that the
// period is still). Yaw is not observable from an IMU at rest; the caller gives it (from the ground
// truth when comparing, zero otherwise).
#include <cstdint>
#include <span>

#include "strata/core/status.hpp"
#include "strata/estimator/ins/gyro_rest_calibration.hpp"
#include "strata/estimator/ins/imu_noise.hpp"
#include "strata/estimator/ins/imu_sample.hpp"

namespace strata::estimator::stereo {

struct StaticInitialisation {
  Quat q_world_body = Quat::Identity();  // world: z up (gravity along -z)
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  // Z-Y-X Euler angles of q_world_body
  Vec3 gyro_bias_rad_s = Vec3::Zero();
  double gyro_bias_sigma_rad_s = 0.0;
  Vec3 mean_specific_force_m_s2 = Vec3::Zero();
  std::uint64_t samples = 0;
  double still_s = 0.0;
  std::uint64_t still_windows = 0, moving_windows = 0;
};

// Uses the samples with begin <= t <= end. Fails (naming the reason) when there are none, when
// GyroRestCalibration finds no still period of config.min_windows windows, or when the mean specific
// force is far from gravity.
core::InitResult<StaticInitialisation> initialise_static(std::span<const ImuSample> samples, core::Timestamp begin,
                                                         core::Timestamp end, double yaw_rad,
                                                         const GyroRestCalibrationConfig& config);

// GyroRestCalibration's settings for a multirotor standing with its motors idling, as EuRoC's Firefly
// before take-off: in one-second windows of V1_01's first 5 s the rates scatter by 0.008-0.08 rad/s
// and the specific force by 0.12-1.1 m/s^2 per axis, up to 39 times what the noise densities say
// (0.0024 rad/s, 0.028 m/s^2 at 200 Hz). The scatter limit is therefore 50 times the noise; the
// window means then scatter by about 3e-3 rad/s, so they must repeat within 0.5 deg/s (8.7e-3 rad/s).
// A flight still fails (tested on V1_01 60 s in).
GyroRestCalibrationConfig idling_rest_config(const ImuNoise& noise, double sample_rate_hz);

// The unit vector of "up" in the body frame that an attitude implies: R_world_body^T z.
Vec3 up_in_body(const Quat& q_world_body);

// The angle between two attitudes' up directions: the tilt error, blind to yaw.
double tilt_error_rad(const Quat& a, const Quat& b);

}  // namespace strata::estimator::stereo

#pragma once
// The gyroscope's turn-on offset, measured while the vehicle stands still before take-off (as
// ArduPilot's start-up gyro calibration and PX4's at-rest offset learning do). Without a heading
// reference the filter can learn the z offset only in turns: started with the datasheet's ±1 °/s as
// its sigma, it turns every straight line into a heading drift. Standing still, the mean rate is the
// offset to within the noise over the still time.
//
// Samples go into windows of `window_samples`. A window is still when every axis' rate and specific
// force scatter no more than `max_std_ratio` times the noise model says, the specific force is within
// `max_gravity_error_m_s2` of gravity, and its mean rate repeats the previous still window's within
// `repeat_rad_s` (a slow turn has a steady rate too, but not one that stays put once the vehicle
// stops). Consecutive still windows form a still period; the latest period of at least
// `min_windows` windows is the result, so a vehicle carried out, set down and left gives the offset
// of its last rest. Its sigma is the noise over the period, floored at `repeat_rad_s` (what the
// offset may shift in flight, from warm-up, is larger than the noise). Fixed size, no allocation.
#include <cstdint>

#include "strata/estimator/ins/imu_noise.hpp"
#include "strata/estimator/ins/imu_sample.hpp"
#include "strata/estimator/ins/nominal_state.hpp"

namespace strata::estimator {

struct GyroRestCalibrationConfig {
  ImuNoise noise;
  double sample_rate_hz = 500.0;
  int window_samples = 500;
  int min_windows = 3;
  double max_std_ratio = 3.0;
  double max_gravity_error_m_s2 = 0.5;
  double repeat_rad_s = 0.1 * 3.14159265358979 / 180.0;  // 0.1 °/s
};

struct GyroOffset {
  Vec3 rate_rad_s = Vec3::Zero();  // in the IMU frame
  double sigma_rad_s = 0.0;        // per axis
  double still_s = 0.0;            // length of the still period it was measured over
};

class GyroRestCalibration {
 public:
  explicit GyroRestCalibration(const GyroRestCalibrationConfig& config = {});

  void add(const ImuSample& sample);
  // The vehicle is known to move (its GNSS velocity says so): the open window and period end here.
  void interrupt();
  // The latest still period's offset, once one was long enough.
  bool calibrated() const { return have_result_; }
  const GyroOffset& offset() const { return result_; }
  std::uint64_t still_windows() const { return still_windows_; }
  std::uint64_t moving_windows() const { return moving_windows_; }

 private:
  void close_window();
  void clear_window();

  GyroRestCalibrationConfig config_;
  // The open window: sums for the mean and the scatter.
  Vec3 gyro_sum_ = Vec3::Zero(), gyro_sq_ = Vec3::Zero(), accel_sum_ = Vec3::Zero(), accel_sq_ = Vec3::Zero();
  int count_ = 0;
  // The still period so far: consecutive still windows.
  Vec3 period_sum_ = Vec3::Zero();
  Vec3 previous_mean_ = Vec3::Zero();
  int period_windows_ = 0;
  GyroOffset result_;
  bool have_result_ = false;
  std::uint64_t still_windows_ = 0, moving_windows_ = 0;
};

}  // namespace strata::estimator

#include "strata/estimator/ins/gyro_rest_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace strata::estimator {

GyroRestCalibration::GyroRestCalibration(const GyroRestCalibrationConfig& config) : config_(config) {
  config_.window_samples = std::max(config_.window_samples, 2);
  config_.min_windows = std::max(config_.min_windows, 1);
}

void GyroRestCalibration::add(const ImuSample& s) {
  gyro_sum_ += s.gyro_imu_rad_s;
  gyro_sq_ += s.gyro_imu_rad_s.cwiseProduct(s.gyro_imu_rad_s);
  accel_sum_ += s.accel_imu_m_s2;
  accel_sq_ += s.accel_imu_m_s2.cwiseProduct(s.accel_imu_m_s2);
  if (++count_ == config_.window_samples) close_window();
}

void GyroRestCalibration::interrupt() {
  clear_window();
  period_windows_ = 0;
  period_sum_.setZero();
}

void GyroRestCalibration::clear_window() {
  gyro_sum_.setZero();
  gyro_sq_.setZero();
  accel_sum_.setZero();
  accel_sq_.setZero();
  count_ = 0;
}

void GyroRestCalibration::close_window() {
  const double n = static_cast<double>(count_);
  const Vec3 gyro_mean = gyro_sum_ / n, accel_mean = accel_sum_ / n;
  const Vec3 gyro_var = (gyro_sq_ / n - gyro_mean.cwiseProduct(gyro_mean)).cwiseMax(0.0);
  const Vec3 accel_var = (accel_sq_ / n - accel_mean.cwiseProduct(accel_mean)).cwiseMax(0.0);
  clear_window();

  // The noise model's scatter of one sample at this rate: density times the square root of the rate.
  const double root_rate = std::sqrt(config_.sample_rate_hz);
  const double gyro_limit = config_.max_std_ratio * config_.noise.gyro_noise_density_rad_s_sqrt_hz * root_rate;
  const double accel_limit = config_.max_std_ratio * config_.noise.accel_noise_density_m_s2_sqrt_hz * root_rate;
  const bool quiet = gyro_var.maxCoeff() <= gyro_limit * gyro_limit && accel_var.maxCoeff() <= accel_limit * accel_limit &&
                     std::abs(accel_mean.norm() - kStandardGravity_m_s2) <= config_.max_gravity_error_m_s2;
  const bool repeats = period_windows_ == 0 || (gyro_mean - previous_mean_).cwiseAbs().maxCoeff() <= config_.repeat_rad_s;
  if (!quiet || !repeats) {
    ++moving_windows_;
    period_windows_ = 0;
    period_sum_.setZero();
    if (!quiet) return;
    // A quiet window that does not repeat the last one starts a new period.
  }
  ++still_windows_;
  period_sum_ += gyro_mean;
  previous_mean_ = gyro_mean;
  ++period_windows_;
  if (period_windows_ < config_.min_windows) return;
  const double samples = static_cast<double>(period_windows_) * n;
  result_.rate_rad_s = period_sum_ / static_cast<double>(period_windows_);
  result_.sigma_rad_s = std::max(std::sqrt(gyro_var.maxCoeff() / samples), config_.repeat_rad_s);
  result_.still_s = samples / config_.sample_rate_hz;
  have_result_ = true;
}

}  // namespace strata::estimator

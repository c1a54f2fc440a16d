// The gyroscope offset measured at rest: found to within the noise over the still time while the
// IMU stands still, refused while it shakes or tilts, and taken from the last rest only.
#include "strata/estimator/ins/gyro_rest_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "strata/core/random.hpp"

namespace strata::estimator {
namespace {

constexpr double kRate_hz = 500.0;

Vec3 white(core::Rng& rng, double sigma) {
  Vec3 n;
  for (int i = 0; i < 3; ++i) n[i] = sigma * rng.normal();  // drawn in order, whatever the compiler
  return n;
}

// An IMU lying flat at `offset`, with the noise model's white noise, for `seconds`; `turn_rad_s`
// rolls it about x, so gravity turns in the sensor frame.
void stand(GyroRestCalibration& cal, core::Rng& rng, double& t_s, double seconds, const Vec3& offset,
           double turn_rad_s = 0.0, double shake = 1.0) {
  const ImuNoise noise;
  const double gyro_sigma = shake * noise.gyro_noise_density_rad_s_sqrt_hz * std::sqrt(kRate_hz);
  const double accel_sigma = shake * noise.accel_noise_density_m_s2_sqrt_hz * std::sqrt(kRate_hz);
  const int n = static_cast<int>(std::lround(seconds * kRate_hz));
  for (int i = 0; i < n; ++i) {
    t_s += 1.0 / kRate_hz;
    const double roll = turn_rad_s * t_s;
    ImuSample s;
    s.t = core::Timestamp{static_cast<std::int64_t>(std::llround(t_s * 1e9))};
    s.gyro_imu_rad_s = offset + Vec3(turn_rad_s, 0.0, 0.0) + white(rng, gyro_sigma);
    s.accel_imu_m_s2 = kStandardGravity_m_s2 * Vec3(0.0, std::sin(roll), std::cos(roll)) +
                       white(rng, accel_sigma);
    cal.add(s);
  }
}

GyroRestCalibrationConfig config() {
  GyroRestCalibrationConfig c;
  c.sample_rate_hz = kRate_hz;
  c.window_samples = 500;
  c.min_windows = 3;
  return c;
}

TEST(GyroRestCalibration, MeasuresTheTurnOnOffsetWhileStill) {
  GyroRestCalibration cal(config());
  core::Rng rng(7);
  double t = 0.0;
  const Vec3 offset(0.012, -0.015, 0.017);  // about the BMI055's ±1 °/s
  stand(cal, rng, t, 2.0, offset);
  EXPECT_FALSE(cal.calibrated());  // two windows: not yet
  stand(cal, rng, t, 8.0, offset);
  ASSERT_TRUE(cal.calibrated());
  EXPECT_DOUBLE_EQ(cal.offset().still_s, 10.0);
  // Noise over 10 s at 500 Hz: 0.0055 / sqrt(5000) rad/s per axis.
  EXPECT_LT((cal.offset().rate_rad_s - offset).cwiseAbs().maxCoeff(), 4.0 * 0.0055 / std::sqrt(5000.0));
  // The sigma is floored at what the offset may shift after the rest, not the noise.
  EXPECT_DOUBLE_EQ(cal.offset().sigma_rad_s, config().repeat_rad_s);
  EXPECT_EQ(cal.moving_windows(), 0u);
}

TEST(GyroRestCalibration, RefusesAShakingOrTurningImu) {
  GyroRestCalibration cal(config());
  core::Rng rng(8);
  double t = 0.0;
  stand(cal, rng, t, 5.0, Vec3::Zero(), 0.0, 5.0);  // five times the noise: motors running
  stand(cal, rng, t, 5.0, Vec3::Zero(), 0.1);       // rolling at 0.1 rad/s: gravity turns by 5.7° a window
  EXPECT_FALSE(cal.calibrated());
  EXPECT_EQ(cal.still_windows(), 0u);
  EXPECT_EQ(cal.moving_windows(), 10u);
}

TEST(GyroRestCalibration, TakesTheLastRestAndStartsAgainAfterAnInterruption) {
  GyroRestCalibration cal(config());
  core::Rng rng(9);
  double t = 0.0;
  stand(cal, rng, t, 4.0, Vec3(0.01, 0.0, 0.0));
  ASSERT_TRUE(cal.calibrated());
  // Set down again with a different offset (after a power cycle): a quiet window that does not
  // repeat the last one starts a new period, which replaces the old result once long enough.
  stand(cal, rng, t, 2.0, Vec3(0.0, 0.0, -0.01));
  EXPECT_NEAR(cal.offset().rate_rad_s.x(), 0.01, 1e-3);
  stand(cal, rng, t, 1.0, Vec3(0.0, 0.0, -0.01));
  EXPECT_NEAR(cal.offset().rate_rad_s.z(), -0.01, 1e-3);
  EXPECT_DOUBLE_EQ(cal.offset().still_s, 3.0);
  // The vehicle moved (its GNSS said so): a new period needs three whole windows after that.
  cal.interrupt();
  stand(cal, rng, t, 2.5, Vec3(0.0, 0.02, 0.0));
  EXPECT_NEAR(cal.offset().rate_rad_s.z(), -0.01, 1e-3);  // still the previous rest
  stand(cal, rng, t, 0.5, Vec3(0.0, 0.02, 0.0));
  EXPECT_NEAR(cal.offset().rate_rad_s.y(), 0.02, 1e-3);
}

}  // namespace
}  // namespace strata::estimator

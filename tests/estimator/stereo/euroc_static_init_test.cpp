// The EuRoC V1_01 micro subset (../shared/data/euroc_v101_micro, README.md there): the reader on real
// files and the static initialisation against the ground truth. Built only when the folder exists.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/stereo/euroc_dataset.hpp"
#include "strata/estimator/stereo/static_initialisation.hpp"

namespace strata::estimator::stereo {
namespace {

const std::string kRoot = STRATA_EUROC_V101_MICRO;

GyroRestCalibrationConfig rest_config(const EurocDataset& d) { return idling_rest_config(d.imu.noise, d.imu.rate_hz); }

TEST(EurocV101Micro, ReaderFindsWhatTheReadmeLists) {
  const auto read = read_euroc(kRoot);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const EurocDataset& d = read.value();
  EXPECT_EQ(d.imu.samples.size(), 29120u);
  EXPECT_EQ(d.frames.size(), 95u);
  EXPECT_EQ(d.rows_without_png, 4u);  // cam1's last four rows
  EXPECT_EQ(d.bad_csv_lines, 0u);
  EXPECT_EQ(d.frames.front().t.ns, 1403715273262142976);
  EXPECT_DOUBLE_EQ(d.camera_rate_hz, 20.0);
  // README: cam1 at (0.11007, -0.00016, 0.00089) m in the cam0 frame.
  const Vec3 cam1_in_cam0 = d.rig.T_body_cam0.q.conjugate() * (d.rig.T_body_cam1.t_m - d.rig.T_body_cam0.t_m);
  EXPECT_NEAR(cam1_in_cam0.x(), 0.11007, 2e-5);
  EXPECT_NEAR(cam1_in_cam0.norm(), 0.1101, 1e-4);
}

// The ground truth's gyro bias at t0 (groundtruth/V1_01_easy.csv, bwx bwy bwz) and its pose at t0
// (groundtruth/V1_01_easy.txt, OpenVINS's vicon2gt).
const Vec3 kGroundTruthGyroBias(-0.00224703, 0.0215352, 0.0770299);

TEST(EurocV101Micro, StaticInitialisationMatchesTheGroundTruth) {
  const auto read = read_euroc(kRoot);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const EurocDataset& d = read.value();
  const auto truth = eval::read_tum(kRoot + "/groundtruth/V1_01_easy.txt");
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  const eval::StampedPose& gt0 = truth.value().front();
  ASSERT_EQ(gt0.time.ns / 1'000'000, d.frames.front().t.ns / 1'000'000);

  const core::Timestamp t0 = d.frames.front().t;
  const double yaw = euler_zyx_from_quat(gt0.q_world_body).z();
  const auto init = initialise_static(d.imu.samples, t0, d.frames.back().t, yaw, rest_config(d));
  ASSERT_TRUE(init.ok()) << init.error().message;
  const StaticInitialisation& s = init.value();
  EXPECT_NEAR(static_cast<double>(s.samples), 941.0, 1.0);  // 4.7 s at 200 Hz
  EXPECT_EQ(s.moving_windows, 0u);
  EXPECT_EQ(s.still_windows, 4u);  // four whole seconds
  // Gyro bias: the ground truth's is a batch fit over the whole 145 s flight, the mean here is over
  // 4 s with the motors idling, whose vibration makes each rate scatter far beyond the sensor noise.
  // The tolerance per axis is 4 standard errors of that mean, from the scatter measured here.
  Vec3 sum = Vec3::Zero(), sum_sq = Vec3::Zero();
  double n = 0.0;
  for (const ImuSample& x : d.imu.samples) {
    if (x.t < t0 || x.t >= t0 + core::Duration::seconds(4)) continue;
    sum += x.gyro_imu_rad_s;
    sum_sq += x.gyro_imu_rad_s.cwiseProduct(x.gyro_imu_rad_s);
    n += 1.0;
  }
  const Vec3 scatter = (sum_sq / n - (sum / n).cwiseProduct(sum / n)).cwiseSqrt();
  const Vec3 tolerance = 4.0 * scatter / std::sqrt(n);
  const Vec3 bias_error = s.gyro_bias_rad_s - kGroundTruthGyroBias;
  for (int axis = 0; axis < 3; ++axis) EXPECT_LT(std::abs(bias_error[axis]), tolerance[axis]) << "axis " << axis;
  // Tilt: the accelerometer bias (-0.018, 0.066, 0.031) m/s^2 of the ground truth alone tilts the mean
  // specific force by |b_perp| / g = 0.07 / 9.8 = 0.4 deg, so 1 deg is the bound (measured 0.60 deg);
  // with the ground truth's accelerometer bias removed it must be better (measured 0.24 deg, bound
  // 0.3 deg; the ground truth's own attitude is uncertain by more: its two versions differ by 5.5 deg).
  const double tilt_deg = tilt_error_rad(s.q_world_body, gt0.q_world_body) * 180.0 / M_PI;
  EXPECT_LT(tilt_deg, 1.0);
  std::vector<ImuSample> corrected(d.imu.samples.begin(), d.imu.samples.end());
  for (ImuSample& x : corrected) x.accel_imu_m_s2 -= Vec3(-0.0180115, 0.0659796, 0.0309774);
  const auto unbiased = initialise_static(corrected, t0, d.frames.back().t, yaw, rest_config(d));
  ASSERT_TRUE(unbiased.ok());
  EXPECT_LT(tilt_error_rad(unbiased.value().q_world_body, gt0.q_world_body) * 180.0 / M_PI, 0.3);
  std::printf("static init: tilt error %.3f deg (%.3f deg with the ground truth's accel bias removed), "
              "gyro bias error (%.2e, %.2e, %.2e) rad/s, tolerance (%.2e, %.2e, %.2e)\n",
              tilt_deg, tilt_error_rad(unbiased.value().q_world_body, gt0.q_world_body) * 180.0 / M_PI,
              s.gyro_bias_rad_s.x() - kGroundTruthGyroBias.x(), s.gyro_bias_rad_s.y() - kGroundTruthGyroBias.y(),
              s.gyro_bias_rad_s.z() - kGroundTruthGyroBias.z(), tolerance.x(), tolerance.y(), tolerance.z());
}

TEST(EurocV101Micro, AMovingStartIsRefused) {
  const auto read = read_euroc(kRoot);
  ASSERT_TRUE(read.ok());
  // The flight: 60 s to 70 s after the start the vehicle is in the air.
  const core::Timestamp t = read.value().frames.front().t + core::Duration::seconds(60);
  const auto init = initialise_static(read.value().imu.samples, t, t + core::Duration::seconds(10), 0.0,
                                      rest_config(read.value()));
  ASSERT_FALSE(init.ok());
  EXPECT_NE(init.error().message.find("was not still"), std::string::npos) << init.error().message;
}

}  // namespace
}  // namespace strata::estimator::stereo

// D435i HID IMU codec: reports from hand-written bytes, scaling, axis alignment, feature reports.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "strata/drivers/d435i/hid_imu.hpp"

namespace strata::drivers::d435i {
namespace {

// accel, ts = 0x0000000112345678 µs, x = 1000, y = −2000, z = 0x7FFF, custom1 = 0xAABBCCDD.
constexpr std::array<std::uint8_t, 32> kAccelReport{
    0x01, 0x00, 0x78, 0x56, 0x34, 0x12, 0x01, 0x00, 0x00, 0x00,  // id, unknown, u64 ts
    0xE8, 0x03, 0x30, 0xF8, 0xFF, 0x7F,                          // x = 1000, y = -2000, z = 32767
    0xDD, 0xCC, 0xBB, 0xAA, 0x00, 0x00, 0x00, 0x00,              // custom1, custom2
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};

TEST(D435iHidImu, ParsesEveryField) {
  const auto r = parse_imu_report(kAccelReport);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().report_id, kReportIdAccel);
  EXPECT_EQ(r.value().timestamp_us, 0x0000000112345678ull);
  EXPECT_EQ(r.value().x, 1000);
  EXPECT_EQ(r.value().y, -2000);
  EXPECT_EQ(r.value().z, 32767);
  EXPECT_EQ(r.value().custom1, 0xAABBCCDDu);
  EXPECT_EQ(r.value().custom2, 0u);
}

TEST(D435iHidImu, RejectsBadLengthAndUnknownId) {
  EXPECT_EQ(parse_imu_report(std::span<const std::uint8_t>(kAccelReport.data(), 31)).error().code(),
            core::ErrorCode::corrupt_data);
  std::array<std::uint8_t, 33> longer{};
  longer[0] = 1;
  EXPECT_FALSE(parse_imu_report(longer).ok());
  auto bad = kAccelReport;
  bad[0] = 9;
  EXPECT_EQ(parse_imu_report(bad).error().code(), core::ErrorCode::corrupt_data);
  bad[0] = kReportIdCustom;
  EXPECT_TRUE(parse_imu_report(bad).ok());  // recognised, skipped by the driver
}

TEST(D435iHidImu, AccelScaleIsMilliGAndAlignmentFlipsXAndZ) {
  // 1000 LSB = 1 g. IMU (+1 g, +1 g, +1 g) → depth (−g, +g, −g).
  const Vec3 v = to_depth_frame(ImuSensor::accel, 1000, 1000, 1000);
  EXPECT_NEAR(v.x, -9.80665, 1e-9);
  EXPECT_NEAR(v.y, 9.80665, 1e-9);
  EXPECT_NEAR(v.z, -9.80665, 1e-9);
  const Vec3 w = to_depth_frame(ImuSensor::accel, -250, -1000, 500);
  EXPECT_NEAR(w.x, 0.25 * 9.80665, 1e-9);
  EXPECT_NEAR(w.y, -9.80665, 1e-9);
  EXPECT_NEAR(w.z, -0.5 * 9.80665, 1e-9);
}

TEST(D435iHidImu, GyroScaleIsDeciDegreesPerSecond) {
  // 900 LSB = 90 °/s = π/2 rad/s.
  const Vec3 v = to_depth_frame(ImuSensor::gyro, 900, -900, 10);
  EXPECT_NEAR(v.x, -kPi / 2, 1e-12);
  EXPECT_NEAR(v.y, -kPi / 2, 1e-12);
  EXPECT_NEAR(v.z, -1.0 * kPi / 180.0, 1e-12);
}

TEST(D435iHidImu, EncodeParseRoundTripAndInverseScaling) {
  RawImuReport r;
  r.report_id = kReportIdGyro;
  r.timestamp_us = 0xFFFFFFF0ull;
  r.x = -1;
  r.y = 12345;
  r.z = -32768;
  std::array<std::uint8_t, kImuReportBytes> b;
  encode_imu_report(r, b);
  const auto p = parse_imu_report(b);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.value().timestamp_us, r.timestamp_us);
  EXPECT_EQ(p.value().x, -1);
  EXPECT_EQ(p.value().y, 12345);
  EXPECT_EQ(p.value().z, -32768);
  const auto counts = from_depth_frame(ImuSensor::accel, Vec3{0.0, -9.80665, 0.0});
  EXPECT_EQ(counts[0], 0);
  EXPECT_EQ(counts[1], -1000);
  EXPECT_EQ(counts[2], 0);
  EXPECT_EQ(from_depth_frame(ImuSensor::accel, Vec3{1e6, 0, -1e6})[0], -32768);  // saturates
}

TEST(D435iHidImu, FeatureReportLayout) {
  FeatureReport f;
  f.report_id = 2;
  f.connection_type = 1;
  f.sensor_state = 3;
  f.power = kPowerOn;
  f.min_report = 4;
  f.report = 250;
  f.unknown = 0xBEEF;
  std::array<std::uint8_t, kFeatureReportBytes> b{};
  encode_feature_report(f, b);
  const std::array<std::uint8_t, 9> want{0x02, 0x01, 0x03, 0x02, 0x04, 0xFA, 0x00, 0xEF, 0xBE};
  EXPECT_EQ(b, want);
  const auto p = parse_feature_report(b);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.value().report, 250);
  EXPECT_EQ(p.value().power, kPowerOn);
  EXPECT_EQ(p.value().unknown, 0xBEEF);
  EXPECT_FALSE(parse_feature_report(std::span<const std::uint8_t>(b.data(), 8)).ok());
}

TEST(D435iHidImu, RateFieldsFollowTheLinuxTable) {
  EXPECT_EQ(report_field_for_rate(ImuSensor::accel, 63).value(), 1000);
  EXPECT_EQ(report_field_for_rate(ImuSensor::accel, 250).value(), 333);
  EXPECT_EQ(report_field_for_rate(ImuSensor::gyro, 200).value(), 500);
  EXPECT_EQ(report_field_for_rate(ImuSensor::gyro, 400).value(), 250);
  EXPECT_FALSE(report_field_for_rate(ImuSensor::accel, 100).ok());
  EXPECT_FALSE(report_field_for_rate(ImuSensor::gyro, 250).ok());
  EXPECT_EQ(rate_for_report_field(ImuSensor::gyro, 250), 400);
  EXPECT_EQ(rate_for_report_field(ImuSensor::accel, 7), 0);
}

}  // namespace
}  // namespace strata::drivers::d435i

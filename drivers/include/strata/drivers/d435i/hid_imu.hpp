#pragma once
// Intel RealSense D435i IMU over HID (sensor-protocols.md §3.4): the 32-byte input report, the 9-byte
// feature report that powers a sensor and sets its report interval, scaling and the IMU→depth axis
// alignment diag(−1, 1, −1) (§3.3). Pure functions, no I/O, no allocation.
//
// Choices where the document is silent (documented here, used by the driver and the emulator):
//  * Device time: the u64 timeStamp is read whole, but like librealsense only its low 32 bits feed the
//    clock-domain translator (a 32-bit µs counter, wrap every ~71.6 min, same width as UVC PTS).
//  * Feature report field `report` = 1000 / k with librealsense's Linux `hid_fps_translation`
//    {63:1, 100:1, 200:2, 250:3, 400:4}; only the BMI055 rates (accel 63/250, gyro 200/400) are offered.
//  * Custom reports (id 3, GPIO/temperature) are recognised and skipped, not counted as malformed.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::drivers::d435i {

inline constexpr std::uint16_t kVendorId = 0x8086;
inline constexpr std::uint16_t kProductIdD435i = 0x0B3A;

inline constexpr std::size_t kImuReportBytes = 32;
inline constexpr std::size_t kFeatureReportBytes = 9;

inline constexpr std::uint8_t kReportIdAccel = 1;
inline constexpr std::uint8_t kReportIdGyro = 2;
inline constexpr std::uint8_t kReportIdCustom = 3;

inline constexpr std::uint8_t kPowerOn = 2;   // DEVICE_POWER_D0
inline constexpr std::uint8_t kPowerOff = 6;  // DEVICE_POWER_D4

inline constexpr double kStandardGravity = 9.80665;        // m/s² per g
inline constexpr double kAccelLsbG = 0.001;                // g per LSB
inline constexpr double kGyroLsbDegPerS = 0.1;             // °/s per LSB (default sensitivity)
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kAccelMps2PerLsb = kAccelLsbG * kStandardGravity;
inline constexpr double kGyroRadPerSPerLsb = kGyroLsbDegPerS * kPi / 180.0;

// IMU→depth axis alignment diag(−1, 1, −1) for the D435i (librealsense CAD fallback).
inline constexpr std::array<double, 3> kAxisAlignment{-1.0, 1.0, -1.0};

enum class ImuSensor : std::uint8_t { accel = kReportIdAccel, gyro = kReportIdGyro };

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

// The 32-byte input report as sent (little-endian).
struct RawImuReport {
  std::uint8_t report_id = 0;
  std::uint8_t unknown = 0;
  std::uint64_t timestamp_us = 0;  // FW timestamp, µs
  std::int16_t x = 0, y = 0, z = 0;
  std::uint32_t custom1 = 0, custom2 = 0;
};

// Errors: corrupt_data for a length other than 32 or an unknown report id; a custom report (id 3)
// parses fine (the caller decides to skip it).
core::Result<RawImuReport> parse_imu_report(std::span<const std::uint8_t> bytes);
// Writes a report (used by the emulator and tests); out must hold 32 bytes.
void encode_imu_report(const RawImuReport& r, std::span<std::uint8_t, kImuReportBytes> out);

// Raw s16 counts in the IMU frame → SI units (m/s² or rad/s) in the depth frame (alignment applied).
Vec3 to_depth_frame(ImuSensor sensor, std::int16_t x, std::int16_t y, std::int16_t z);
// Inverse (emulator): SI value in the depth frame → nearest raw counts, saturated to s16.
std::array<std::int16_t, 3> from_depth_frame(ImuSensor sensor, const Vec3& v);

// FEATURE_REPORT {u8 reportId; u8 connectionType; u8 sensorState; u8 power; u8 minReport; u16 report;
// u16 unknown} — 9 bytes, little-endian.
struct FeatureReport {
  std::uint8_t report_id = 0;
  std::uint8_t connection_type = 0;
  std::uint8_t sensor_state = 0;
  std::uint8_t power = kPowerOff;
  std::uint8_t min_report = 0;
  std::uint16_t report = 0;
  std::uint16_t unknown = 0;
};
core::Result<FeatureReport> parse_feature_report(std::span<const std::uint8_t> bytes);
void encode_feature_report(const FeatureReport& f, std::span<std::uint8_t, kFeatureReportBytes> out);

// Rate (Hz) → `report` field; invalid_argument for a rate the BMI055 SKU does not offer.
core::Result<std::uint16_t> report_field_for_rate(ImuSensor sensor, int rate_hz);
// `report` field → rate (Hz), 0 when it matches no supported rate (emulator side).
int rate_for_report_field(ImuSensor sensor, std::uint16_t report);

}  // namespace strata::drivers::d435i

#include "strata/drivers/d435i/hid_imu.hpp"

#include <cmath>

namespace strata::drivers::d435i {

namespace {
std::uint16_t rd16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t rd32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t rd64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(rd32(p)) | (static_cast<std::uint64_t>(rd32(p + 4)) << 32);
}
void wr16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void wr32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void wr64(std::uint8_t* p, std::uint64_t v) {
  wr32(p, static_cast<std::uint32_t>(v));
  wr32(p + 4, static_cast<std::uint32_t>(v >> 32));
}
double lsb(ImuSensor s) { return s == ImuSensor::accel ? kAccelMps2PerLsb : kGyroRadPerSPerLsb; }
std::int16_t sat16(double v) {
  const double r = std::nearbyint(v);
  if (r > 32767.0) return 32767;
  if (r < -32768.0) return -32768;
  return static_cast<std::int16_t>(r);
}
}  // namespace

core::Result<RawImuReport> parse_imu_report(std::span<const std::uint8_t> b) {
  if (b.size() != kImuReportBytes) return core::Status{core::ErrorCode::corrupt_data, "IMU report length != 32"};
  RawImuReport r;
  r.report_id = b[0];
  if (r.report_id != kReportIdAccel && r.report_id != kReportIdGyro && r.report_id != kReportIdCustom) {
    return core::Status{core::ErrorCode::corrupt_data, "unknown IMU report id"};
  }
  r.unknown = b[1];
  r.timestamp_us = rd64(&b[2]);
  r.x = static_cast<std::int16_t>(rd16(&b[10]));
  r.y = static_cast<std::int16_t>(rd16(&b[12]));
  r.z = static_cast<std::int16_t>(rd16(&b[14]));
  r.custom1 = rd32(&b[16]);
  r.custom2 = rd32(&b[20]);
  return r;
}

void encode_imu_report(const RawImuReport& r, std::span<std::uint8_t, kImuReportBytes> out) {
  for (auto& v : out) v = 0;
  out[0] = r.report_id;
  out[1] = r.unknown;
  wr64(&out[2], r.timestamp_us);
  wr16(&out[10], static_cast<std::uint16_t>(r.x));
  wr16(&out[12], static_cast<std::uint16_t>(r.y));
  wr16(&out[14], static_cast<std::uint16_t>(r.z));
  wr32(&out[16], r.custom1);
  wr32(&out[20], r.custom2);
}

Vec3 to_depth_frame(ImuSensor sensor, std::int16_t x, std::int16_t y, std::int16_t z) {
  const double k = lsb(sensor);
  return Vec3{kAxisAlignment[0] * k * x, kAxisAlignment[1] * k * y, kAxisAlignment[2] * k * z};
}

std::array<std::int16_t, 3> from_depth_frame(ImuSensor sensor, const Vec3& v) {
  const double k = lsb(sensor);
  // diag(±1) is its own inverse.
  return {sat16(kAxisAlignment[0] * v.x / k), sat16(kAxisAlignment[1] * v.y / k), sat16(kAxisAlignment[2] * v.z / k)};
}

core::Result<FeatureReport> parse_feature_report(std::span<const std::uint8_t> b) {
  if (b.size() < kFeatureReportBytes) return core::Status{core::ErrorCode::corrupt_data, "feature report < 9 bytes"};
  FeatureReport f;
  f.report_id = b[0];
  f.connection_type = b[1];
  f.sensor_state = b[2];
  f.power = b[3];
  f.min_report = b[4];
  f.report = rd16(&b[5]);
  f.unknown = rd16(&b[7]);
  return f;
}

void encode_feature_report(const FeatureReport& f, std::span<std::uint8_t, kFeatureReportBytes> out) {
  out[0] = f.report_id;
  out[1] = f.connection_type;
  out[2] = f.sensor_state;
  out[3] = f.power;
  out[4] = f.min_report;
  wr16(&out[5], f.report);
  wr16(&out[7], f.unknown);
}

core::Result<std::uint16_t> report_field_for_rate(ImuSensor sensor, int rate_hz) {
  // hid_fps_translation (Linux): 63:1, 200:2, 250:3, 400:4; report = 1000 / k.
  if (sensor == ImuSensor::accel) {
    if (rate_hz == 63) return std::uint16_t{1000};
    if (rate_hz == 250) return std::uint16_t{333};
  } else {
    if (rate_hz == 200) return std::uint16_t{500};
    if (rate_hz == 400) return std::uint16_t{250};
  }
  return core::Status{core::ErrorCode::invalid_argument, "IMU rate not offered by the D435i (BMI055)"};
}

int rate_for_report_field(ImuSensor sensor, std::uint16_t report) {
  if (sensor == ImuSensor::accel) {
    if (report == 1000) return 63;
    if (report == 333) return 250;
  } else {
    if (report == 500) return 200;
    if (report == 250) return 400;
  }
  return 0;
}

}  // namespace strata::drivers::d435i

#pragma once
// BMI055 FIFO frames to SI units. Both dies store a frame as six bytes, X, Y, Z each LSB first:
// the accelerometer's 12-bit values are left-justified (LSB byte bits 7..4 = data[3:0], MSB byte =
// data[11:4]); the gyroscope's are plain 16-bit two's complement.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace strata::drivers::bmi055 {

inline constexpr double kStandardGravity_mps2 = 9.80665;
inline constexpr double kPi = 3.14159265358979323846;

struct RawTriplet {
  std::int16_t x = 0;
  std::int16_t y = 0;
  std::int16_t z = 0;
};

// Sign-extended 12-bit counts in [-2048, 2047].
RawTriplet decode_accel_frame(std::span<const std::uint8_t, 6> frame);
// 16-bit counts. INT16_MIN on an axis is the negative full-scale code.
RawTriplet decode_gyro_frame(std::span<const std::uint8_t, 6> frame);
// The gyro returns 0x8000 on every axis when its FIFO is read empty: such a frame carries no data.
bool is_empty_gyro_frame(const RawTriplet& raw);

// Scale factors from the range codes read back from the chip; 0 for a code the chip does not define.
double accel_mps2_per_lsb(std::uint8_t pmu_range_code);
double gyro_radps_per_lsb(std::uint8_t range_code);

struct Vector3 {
  double x = 0;
  double y = 0;
  double z = 0;
};

struct DecodedFrame {
  Vector3 value;          // m/s² (accel) or rad/s (gyro), sensor frame
  bool saturated = false; // an axis sat at a full-scale code
};

// INT16_MIN is mapped to -INT16_MAX so that both full-scale ends have the same magnitude and negating
// the value (e.g. for a FLU → FRD rotation) can never overflow (PX4's lesson).
DecodedFrame scale_accel(const RawTriplet& raw, double mps2_per_lsb);
DecodedFrame scale_gyro(const RawTriplet& raw, double radps_per_lsb);

// Decodes whole frames from a burst read of FIFO_DATA into `out`; returns how many were written.
// Empty gyro frames are skipped and counted in `empty_frames`.
std::size_t decode_accel_fifo(std::span<const std::uint8_t> bytes, double mps2_per_lsb, std::span<DecodedFrame> out);
std::size_t decode_gyro_fifo(std::span<const std::uint8_t> bytes, double radps_per_lsb, std::span<DecodedFrame> out,
                             std::size_t& empty_frames);

}  // namespace strata::drivers::bmi055

#include "strata/drivers/bmi055/fifo_decode.hpp"

#include <limits>

#include "strata/drivers/bmi055/registers.hpp"

namespace strata::drivers::bmi055 {

namespace {

std::int16_t le16(std::uint8_t lsb, std::uint8_t msb) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(msb << 8 | lsb));
}

// Arithmetic right shift of the left-justified word; C++20 defines >> on negative values as such.
std::int16_t accel12(std::uint8_t lsb, std::uint8_t msb) { return static_cast<std::int16_t>(le16(lsb, msb) >> 4); }

constexpr std::int16_t kAccelMin = -2048;
constexpr std::int16_t kAccelMax = 2047;
constexpr std::int16_t kGyroMin = std::numeric_limits<std::int16_t>::min();
constexpr std::int16_t kGyroMax = std::numeric_limits<std::int16_t>::max();

double symmetric(std::int16_t v, std::int16_t min_code, std::int16_t max_code) {
  return v == min_code ? -static_cast<double>(max_code) : static_cast<double>(v);
}

DecodedFrame scale(const RawTriplet& raw, double k, std::int16_t min_code, std::int16_t max_code) {
  DecodedFrame f;
  f.value = Vector3{symmetric(raw.x, min_code, max_code) * k, symmetric(raw.y, min_code, max_code) * k,
                    symmetric(raw.z, min_code, max_code) * k};
  for (const std::int16_t v : {raw.x, raw.y, raw.z})
    if (v == min_code || v == max_code) f.saturated = true;
  return f;
}

}  // namespace

RawTriplet decode_accel_frame(std::span<const std::uint8_t, 6> b) {
  return RawTriplet{accel12(b[0], b[1]), accel12(b[2], b[3]), accel12(b[4], b[5])};
}

RawTriplet decode_gyro_frame(std::span<const std::uint8_t, 6> b) {
  return RawTriplet{le16(b[0], b[1]), le16(b[2], b[3]), le16(b[4], b[5])};
}

bool is_empty_gyro_frame(const RawTriplet& raw) {
  return raw.x == kGyroMin && raw.y == kGyroMin && raw.z == kGyroMin;
}

double accel_mps2_per_lsb(std::uint8_t pmu_range_code) {
  const double lsb = accel::lsb_per_g(pmu_range_code);
  return lsb > 0 ? kStandardGravity_mps2 / lsb : 0.0;
}

double gyro_radps_per_lsb(std::uint8_t range_code) {
  const double lsb = gyro::lsb_per_dps(range_code);
  return lsb > 0 ? (kPi / 180.0) / lsb : 0.0;
}

DecodedFrame scale_accel(const RawTriplet& raw, double mps2_per_lsb) {
  return scale(raw, mps2_per_lsb, kAccelMin, kAccelMax);
}

DecodedFrame scale_gyro(const RawTriplet& raw, double radps_per_lsb) {
  return scale(raw, radps_per_lsb, kGyroMin, kGyroMax);
}

std::size_t decode_accel_fifo(std::span<const std::uint8_t> bytes, double mps2_per_lsb, std::span<DecodedFrame> out) {
  std::size_t n = 0;
  for (std::size_t off = 0; off + kFrameBytes <= bytes.size() && n < out.size(); off += kFrameBytes)
    out[n++] = scale_accel(decode_accel_frame(bytes.subspan(off).first<6>()), mps2_per_lsb);
  return n;
}

std::size_t decode_gyro_fifo(std::span<const std::uint8_t> bytes, double radps_per_lsb, std::span<DecodedFrame> out,
                             std::size_t& empty_frames) {
  std::size_t n = 0;
  for (std::size_t off = 0; off + kFrameBytes <= bytes.size() && n < out.size(); off += kFrameBytes) {
    const RawTriplet raw = decode_gyro_frame(bytes.subspan(off).first<6>());
    if (is_empty_gyro_frame(raw)) {
      ++empty_frames;
      continue;
    }
    out[n++] = scale_gyro(raw, radps_per_lsb);
  }
  return n;
}

}  // namespace strata::drivers::bmi055

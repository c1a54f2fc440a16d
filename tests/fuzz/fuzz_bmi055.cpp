// The BMI055 driver on a bus whose every read returns fuzz bytes (writes are accepted; the stream
// running dry fails the transfer): no crash, no out-of-bounds access, published values within the
// widest full scale the chip can be set to, and per-sensor timestamps strictly increasing.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "strata/core/clock.hpp"
#include "strata/drivers/bmi055/driver.hpp"

namespace {
namespace bmi = strata::drivers::bmi055;
namespace core = strata::core;

class FuzzBus final : public strata::hal::I2cDevice {
 public:
  FuzzBus(const std::uint8_t*& data, std::size_t& size) : data_(data), size_(size) {}
  std::string_view name() const override { return "fuzz:i2c"; }
  std::uint8_t address() const override { return 0x18; }
  core::Status transfer(std::span<const std::uint8_t> /*send*/, std::span<std::uint8_t> recv) override {
    if (recv.empty()) return core::Status::success();
    if (size_ == 0) return core::Status{core::ErrorCode::io_error, "fuzz input exhausted"};
    const std::size_t n = recv.size() < size_ ? recv.size() : size_;
    std::memcpy(recv.data(), data_, n);
    std::memset(recv.data() + n, 0, recv.size() - n);
    data_ += n;
    size_ -= n;
    return core::Status::success();
  }

 private:
  const std::uint8_t*& data_;
  std::size_t& size_;
};

constexpr double kMaxAccel_mps2 = 16.0 * bmi::kStandardGravity_mps2 + 1e-9;
constexpr double kMaxRate_radps = 2000.0 * bmi::kPi / 180.0;  // 32767 / 16.4 °/s at the widest range

bool within(const bmi::Vector3& v, double limit) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::abs(v.x) <= limit &&
         std::abs(v.y) <= limit && std::abs(v.z) <= limit;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Both dies read from the one stream, in the order the driver asks.
  FuzzBus accel(data, size);
  FuzzBus gyro(data, size);
  core::SimulatedClock clock;
  auto driver = std::make_unique<bmi::Bmi055Driver>("fuzz", accel, gyro, nullptr, clock);
  core::Timestamp last[2] = {};  // the first read comes after the 30 ms reset wait
  for (int i = 0; i < 4000 && size > 0; ++i) {
    clock.advance_to(clock.now() + core::Duration::milliseconds(1));
    driver->step(clock.now());
    bmi::ImuSample s;
    while (driver->samples().try_pop(s)) {
      const bool is_accel = s.sensor == bmi::ImuSensor::accel;
      if (!within(s.value, is_accel ? kMaxAccel_mps2 : kMaxRate_radps)) __builtin_trap();
      core::Timestamp& t = last[is_accel ? 0 : 1];
      if (s.time <= t) __builtin_trap();
      t = s.time;
    }
  }
  if (std::strlen(driver->last_error()) >= 192) __builtin_trap();
  return 0;
}

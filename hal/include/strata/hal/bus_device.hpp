#pragma once
// One register-level peripheral on SPI or I2C, after ArduPilot's AP_HAL::Device: a single transfer
// primitive and register helpers on top of it.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "strata/core/status.hpp"

namespace strata::hal {

class BusDevice {
 public:
  virtual ~BusDevice() = default;
  virtual std::string_view name() const = 0;

  // One transaction: writes `send`, then reads recv.size() bytes (one chip-select assertion on SPI,
  // a repeated start on I2C). Either span may be empty.
  virtual core::Status transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) = 0;

  // Burst read starting at first_register (auto-increment).
  core::Status read_registers(std::uint8_t first_register, std::span<std::uint8_t> out) {
    const std::uint8_t address = static_cast<std::uint8_t>(first_register | read_flag());
    return transfer(std::span<const std::uint8_t>(&address, 1), out);
  }
  core::Result<std::uint8_t> read_register(std::uint8_t reg) {
    std::uint8_t value = 0;
    const core::Status s = read_registers(reg, std::span<std::uint8_t>(&value, 1));
    if (!s.ok()) return s;
    return value;
  }
  core::Status write_register(std::uint8_t reg, std::uint8_t value) {
    const std::uint8_t bytes[2] = {reg, value};
    return transfer(bytes, {});
  }

 protected:
  // The bit ORed into the register address for reads: 0x80 on SPI (Bosch convention), 0 on I2C.
  virtual std::uint8_t read_flag() const = 0;
};

struct SpiConfig {
  std::string path;                  // e.g. /dev/spidev0.0
  std::uint32_t speed_hz = 10000000; // BMI055: up to 10 MHz
  std::uint8_t mode = 3;             // SPI mode 0..3
};

class SpiDevice : public BusDevice {
 public:
  // Full duplex: rx receives one byte for every byte of tx (same length).
  virtual core::Status transfer_fullduplex(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) = 0;

 protected:
  std::uint8_t read_flag() const override { return 0x80; }
};

struct I2cConfig {
  std::string path;          // e.g. /dev/i2c-1
  std::uint8_t address = 0;  // 7-bit address
};

class I2cDevice : public BusDevice {
 public:
  virtual std::uint8_t address() const = 0;

 protected:
  std::uint8_t read_flag() const override { return 0x00; }
};

}  // namespace strata::hal

#pragma once
// SPI and I2C peripherals as register-level emulators (a chip's register file, FIFO and reset
// behaviour), reached through the same transfer primitive the real bus offers.
#include <cstdint>
#include <span>
#include <string>

#include "strata/core/clock.hpp"
#include "strata/hal/bus_device.hpp"
#include "strata/hal/soft/fault_injector.hpp"

namespace strata::hal::soft {

class BusEmulator {
 public:
  virtual ~BusEmulator() = default;
  // One transaction as the chip sees it: `send` clocked in, then recv.size() bytes clocked out.
  virtual core::Status transaction(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv,
                                   core::Timestamp now) = 0;
  // SPI full duplex: rx[i] is what the chip drives while tx[i] is clocked in.
  virtual core::Status full_duplex(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx,
                                   core::Timestamp now) = 0;
};

struct SoftBusCounters {
  std::uint64_t transactions = 0;
  std::uint64_t failed = 0;
};

// Faults on a register bus: a dropped transaction fails with io_error (a NAK or a bad transfer);
// a corrupted one returns a flipped bit in what was read.
class SoftSpiDevice final : public SpiDevice {
 public:
  SoftSpiDevice(std::string name, const core::Clock& clock, BusEmulator& chip, const FaultPlan& faults = {});
  std::string_view name() const override { return name_; }
  core::Status transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) override;
  core::Status transfer_fullduplex(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) override;
  const SoftBusCounters& counters() const { return counters_; }
  const FaultCounters& fault_counters() const { return faults_.counters(); }

 private:
  std::string name_;
  const core::Clock& clock_;
  BusEmulator& chip_;
  FaultInjector faults_;
  SoftBusCounters counters_;
};

class SoftI2cDevice final : public I2cDevice {
 public:
  SoftI2cDevice(std::string name, std::uint8_t address, const core::Clock& clock, BusEmulator& chip,
                const FaultPlan& faults = {});
  std::string_view name() const override { return name_; }
  std::uint8_t address() const override { return address_; }
  core::Status transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) override;
  const SoftBusCounters& counters() const { return counters_; }
  const FaultCounters& fault_counters() const { return faults_.counters(); }

 private:
  std::string name_;
  std::uint8_t address_;
  const core::Clock& clock_;
  BusEmulator& chip_;
  FaultInjector faults_;
  SoftBusCounters counters_;
};

}  // namespace strata::hal::soft

#pragma once
// A serial line between a driver and a device emulator. Bytes the emulator sends travel at the line's
// real speed (10 bits per byte at the configured baud), wait in a receive buffer of fixed size like a
// tty's (overflow loses bytes and counts them), and meet the injected faults on the way. A baud rate
// that differs from the device's turns every byte into garbage, as on a real wire.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "strata/core/clock.hpp"
#include "strata/hal/serial_port.hpp"
#include "strata/hal/soft/fault_injector.hpp"

namespace strata::hal::soft {

// Where an emulator puts the bytes it sends, stamped with when it started sending them.
class SerialTxSink {
 public:
  virtual ~SerialTxSink() = default;
  // Returns how many bytes the line accepted (the rest are lost and counted by the line).
  virtual std::size_t send(std::span<const std::uint8_t> bytes, core::Timestamp send_time) = 0;
};

class SerialEmulator {
 public:
  virtual ~SerialEmulator() = default;
  // The baud rate the device talks at; a host at another rate receives garbage.
  virtual std::uint32_t device_baud() const = 0;
  virtual void on_host_bytes(std::span<const std::uint8_t> bytes, core::Timestamp now) = 0;
  virtual void on_modem_lines(bool dtr_asserted, bool rts_asserted, core::Timestamp now) = 0;
  // Lets the device produce everything it would have sent up to `now`.
  virtual void produce(core::Timestamp now, SerialTxSink& line) = 0;
};

struct SoftSerialCounters {
  std::uint64_t bytes_to_host = 0;
  std::uint64_t bytes_from_host = 0;
  std::uint64_t rx_overflow = 0;  // bytes lost because the host did not read in time
  std::uint64_t garbled = 0;      // bytes received at the wrong baud
};

class SoftSerialPort final : public SerialPort, private SerialTxSink {
 public:
  // rx_capacity_bytes: the host's receive buffer (a Linux tty holds 4096).
  SoftSerialPort(std::string name, const core::Clock& clock, SerialEmulator& device, std::uint32_t host_baud,
                 std::size_t rx_capacity_bytes = 4096, const FaultPlan& faults = {});

  std::string_view name() const override { return name_; }
  core::Result<std::size_t> read(std::span<std::uint8_t> buf, core::Duration timeout) override;
  core::Result<std::size_t> write(std::span<const std::uint8_t> bytes) override;
  core::Status set_baud(std::uint32_t baud) override;
  core::Status set_dtr(bool asserted) override;
  core::Status set_rts(bool asserted) override;
  core::Status flush_input() override;

  const SoftSerialCounters& counters() const { return counters_; }
  const FaultCounters& fault_counters() const { return faults_.counters(); }
  // Bytes on the wire or in the receive buffer, not yet read.
  std::size_t pending() const { return count_; }

 private:
  std::size_t send(std::span<const std::uint8_t> bytes, core::Timestamp send_time) override;
  core::Duration byte_time() const;

  struct WireByte {
    core::Timestamp arrival;
    std::uint8_t value;
  };
  std::string name_;
  const core::Clock& clock_;
  SerialEmulator& device_;
  std::uint32_t host_baud_;
  bool dtr_ = false;
  bool rts_ = false;
  std::unique_ptr<WireByte[]> ring_;
  std::size_t capacity_;
  std::size_t first_ = 0;
  std::size_t count_ = 0;
  core::Timestamp line_free_at_{};  // when the wire finishes the last byte queued
  FaultInjector faults_;
  SoftSerialCounters counters_;
};

}  // namespace strata::hal::soft

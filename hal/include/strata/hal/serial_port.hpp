#pragma once
// A UART as the drivers see it: bytes in, bytes out, modem lines, baud rate.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::hal {

struct SerialConfig {
  std::string path;             // e.g. /dev/ttyUSB0
  std::uint32_t baud = 115200;  // any rate the adapter supports, 256000 included
};

class SerialPort {
 public:
  virtual ~SerialPort() = default;
  virtual std::string_view name() const = 0;

  // Reads up to buf.size() bytes that have arrived, waiting at most `timeout` for the first one
  // (zero: do not wait). Returns the count, 0 when nothing arrived in time.
  virtual core::Result<std::size_t> read(std::span<std::uint8_t> buf, core::Duration timeout) = 0;
  // Queues bytes for sending; returns how many were accepted.
  virtual core::Result<std::size_t> write(std::span<const std::uint8_t> bytes) = 0;
  virtual core::Status set_baud(std::uint32_t baud) = 0;
  // Modem control lines; on the RPLIDAR A2 an asserted DTR stops the motor.
  virtual core::Status set_dtr(bool asserted) = 0;
  virtual core::Status set_rts(bool asserted) = 0;
  // Discards everything received and not yet read.
  virtual core::Status flush_input() = 0;
};

}  // namespace strata::hal

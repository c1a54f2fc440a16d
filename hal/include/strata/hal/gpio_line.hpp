#pragma once
// One GPIO input line watched for edges (e.g. an IMU's data-ready interrupt). Each edge carries the
// kernel's CLOCK_MONOTONIC timestamp taken in the interrupt handler, which is what IMU timing needs.
#include <cstdint>
#include <string>
#include <string_view>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::hal {

enum class GpioEdgeKind : std::uint8_t { rising, falling, both };

struct GpioConfig {
  std::string chip_path;           // e.g. /dev/gpiochip0
  unsigned line_offset = 0;
  GpioEdgeKind edges = GpioEdgeKind::rising;
  std::string consumer = "strata";
};

struct GpioEdge {
  bool rising = true;
  core::Timestamp time;  // kernel timestamp of the edge
};

class GpioLine {
 public:
  virtual ~GpioLine() = default;
  virtual std::string_view name() const = 0;
  // Waits up to `timeout` for the next edge; true when one was written to `out`.
  virtual core::Result<bool> wait_edge(GpioEdge& out, core::Duration timeout) = 0;
  // Current level of the line.
  virtual core::Result<bool> read_level() = 0;
};

}  // namespace strata::hal

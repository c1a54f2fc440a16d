#pragma once
// Classic CAN 2.0B (11- or 29-bit ids, up to 8 data bytes) with receive filters and receive times.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::hal {

struct CanFrame {
  std::uint32_t id = 0;   // 11 or 29 bits, without flag bits
  bool extended = true;   // 29-bit id (DroneCAN uses only these)
  bool remote = false;
  std::uint8_t dlc = 0;   // 0..8
  std::array<std::uint8_t, 8> data{};
  core::Timestamp time;   // receive time (set by the bus on reception)
};

// A frame passes when (frame.id & mask) == (id & mask) and the id widths agree.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = true;
};

struct CanConfig {
  std::string interface;  // e.g. can0
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual std::string_view name() const = 0;
  virtual core::Status send(const CanFrame& frame) = 0;
  // Waits up to `timeout` for a frame that passes the filters; true when one was written to `out`.
  virtual core::Result<bool> receive(CanFrame& out, core::Duration timeout) = 0;
  // Replaces the filter set; an empty set passes every frame. Start-up use.
  virtual core::Status set_filters(std::span<const CanFilter> filters) = 0;
};

}  // namespace strata::hal

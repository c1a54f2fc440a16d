#pragma once
// A USB HID device (the D435i's IMU): input reports streamed, feature reports to configure it.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::hal {

struct HidConfig {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  int interface_number = -1;  // -1: the first HID interface of the device
};

class HidDevice {
 public:
  virtual ~HidDevice() = default;
  virtual std::string_view name() const = 0;
  // Waits up to `timeout` for one input report; returns its length, 0 when none arrived.
  virtual core::Result<std::size_t> read_input_report(std::span<std::uint8_t> buf, core::Duration timeout) = 0;
  // report[0] is the report id.
  virtual core::Status set_feature_report(std::span<const std::uint8_t> report) = 0;
  // buf[0] must hold the report id; returns the length read including that byte.
  virtual core::Result<std::size_t> get_feature_report(std::span<std::uint8_t> buf) = 0;
  virtual bool connected() const = 0;
};

}  // namespace strata::hal

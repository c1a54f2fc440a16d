#include "strata/hal/io_log/io_event.hpp"

namespace strata::hal::io_log {

const char* to_string(IoCall call) {
  switch (call) {
    case IoCall::serial_read: return "serial read";
    case IoCall::serial_write: return "serial write";
    case IoCall::serial_set_baud: return "serial set_baud";
    case IoCall::serial_set_dtr: return "serial set_dtr";
    case IoCall::serial_set_rts: return "serial set_rts";
    case IoCall::serial_flush_input: return "serial flush_input";
    case IoCall::bus_transfer: return "bus transfer";
    case IoCall::spi_fullduplex: return "spi full-duplex transfer";
    case IoCall::gpio_edge: return "gpio edge";
    case IoCall::gpio_level: return "gpio read_level";
    case IoCall::hid_input_report: return "hid input report";
    case IoCall::hid_set_feature: return "hid set_feature_report";
    case IoCall::hid_get_feature: return "hid get_feature_report";
    case IoCall::usb_control: return "usb control transfer";
    case IoCall::usb_bulk: return "usb bulk transfer";
    case IoCall::usb_interrupt: return "usb interrupt transfer";
    case IoCall::usb_clear_halt: return "usb clear_halt";
    case IoCall::can_receive: return "can receive";
    case IoCall::can_send: return "can send";
    case IoCall::video_frame: return "video frame";
    case IoCall::usb_claim_interface: return "usb claim_interface";
    case IoCall::usb_release_interface: return "usb release_interface";
    case IoCall::usb_reconnect: return "usb reconnect";
    case IoCall::can_set_filters: return "can set_filters";
  }
  return "unknown call";
}

bool is_known(std::uint8_t call) { return call >= 1 && call <= static_cast<std::uint8_t>(IoCall::can_set_filters); }

bool is_data(const IoEvent& e) {
  switch (e.call) {
    case IoCall::serial_read:
    case IoCall::gpio_edge:
    case IoCall::hid_input_report:
    case IoCall::can_receive:
    case IoCall::video_frame:
      return true;
    case IoCall::usb_bulk:
    case IoCall::usb_interrupt:
      return (e.tag & 0x80u) != 0;  // IN endpoints
    default:
      return false;
  }
}

core::Status decode_status(std::int32_t result) {
  if (result >= 0) return core::Status::success();
  // Compared before negating: a corrupt log may hold INT32_MIN, whose negation overflows.
  if (result < -static_cast<std::int32_t>(core::ErrorCode::config_error)) {
    return core::Status{core::ErrorCode::corrupt_data, "replayed call: the log holds an unknown error code"};
  }
  const std::int32_t code = -result;
  return core::Status{static_cast<core::ErrorCode>(code), "replayed from the device log"};
}

}  // namespace strata::hal::io_log

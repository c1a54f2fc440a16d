#pragma once
// What passes a device's HAL boundary, one call at a time: the record the recording taps write and the
// replay devices read back (docs/recording.md, "Device channels"). Each tapped interface logs its calls
// in the order the driver made them; replay gives the drivers the same answers.
//
// Two kinds of call:
//  - data: what the device delivered on its own (serial bytes read, HID input reports, bulk/interrupt
//    IN payloads, CAN frames received, GPIO edges, camera frames). Replay hands each one over when the
//    simulated clock reaches its time.
//  - transactions: everything the host asked for (writes, register transfers, feature reports, control
//    transfers, modem lines). Replay answers them in their logged order, whatever the time, and checks
//    that the driver asked the same question.
#include <cstdint>
#include <span>

#include "strata/core/status.hpp"
#include "strata/core/time.hpp"

namespace strata::hal::io_log {

// Values are stored in the log (strata_msgs/msg/DeviceIo defines them as constants): never renumber.
enum class IoCall : std::uint8_t {
  serial_read = 1,
  serial_write = 2,
  serial_set_baud = 3,
  serial_set_dtr = 4,
  serial_set_rts = 5,
  serial_flush_input = 6,
  bus_transfer = 7,
  spi_fullduplex = 8,
  gpio_edge = 9,
  gpio_level = 10,
  hid_input_report = 11,
  hid_set_feature = 12,
  hid_get_feature = 13,
  usb_control = 14,
  usb_bulk = 15,      // IN payloads are data, OUT ones transactions
  usb_interrupt = 16, // likewise
  usb_clear_halt = 17,
  can_receive = 18,
  can_send = 19,
  video_frame = 20,
  usb_claim_interface = 21,
  usb_release_interface = 22,
  usb_reconnect = 23,
  can_set_filters = 24,
};
const char* to_string(IoCall call);
bool is_known(std::uint8_t call);

struct IoEvent {
  core::Timestamp time;
  IoCall call = IoCall::serial_read;
  std::uint32_t tag = 0;    // endpoint, CAN id and flags, baud, line level ...
  std::int32_t result = 0;  // >= 0: success (a count or value); < 0: minus the ErrorCode
  std::span<const std::uint8_t> request;
  std::span<const std::uint8_t> response;
};

// Data the device delivered (replayed by time), as opposed to a transaction (replayed in order).
bool is_data(const IoEvent& e);

inline std::int32_t encode_error(core::ErrorCode code) { return -static_cast<std::int32_t>(code); }
inline std::int32_t encode_status(const core::Status& s) { return s.ok() ? 0 : encode_error(s.code()); }
// The Status a logged result stands for; the message says it came from the log.
core::Status decode_status(std::int32_t result);

// Where the taps send their events (the recorder's device streams). Called on the driver's task: it
// must not block or allocate. max_payload_bytes() bounds request + response; a tap splits serial reads
// to fit and the sink counts anything larger as a drop.
class IoSink {
 public:
  virtual ~IoSink() = default;
  virtual void on_io(const IoEvent& event) = 0;
  virtual std::size_t max_payload_bytes() const = 0;
};

}  // namespace strata::hal::io_log

#include "strata/hal/io_log/tap_devices.hpp"

#include <algorithm>
#include <array>

#include "io_encoding.hpp"

namespace strata::hal::io_log {

namespace {
std::span<const std::uint8_t> bytes_of(std::span<const std::byte> b) {
  return {reinterpret_cast<const std::uint8_t*>(b.data()), b.size()};
}
}  // namespace

void Tap::log(IoCall call, std::uint32_t tag, std::int32_t result, std::span<const std::uint8_t> request,
              std::span<const std::uint8_t> response, core::Timestamp time) {
  sink_.on_io(IoEvent{time.ns < 0 ? clock_.now() : time, call, tag, result, request, response});
}

// --- serial ---
core::Result<std::size_t> TapSerialPort::read(std::span<std::uint8_t> buf, core::Duration timeout) {
  const core::Result<std::size_t> r = inner_.read(buf, timeout);
  if (!r.ok()) {
    log(IoCall::serial_read, 0, encode_error(r.error().code()));
    return r;
  }
  // Nothing read is not logged (a poll finds nothing most of the time); a large read is split so
  // that each piece fits the sink, which replay joins again.
  const std::size_t piece = std::max<std::size_t>(sink_.max_payload_bytes(), 1);
  for (std::size_t at = 0; at < r.value(); at += piece) {
    const std::size_t n = std::min(piece, r.value() - at);
    log(IoCall::serial_read, 0, static_cast<std::int32_t>(n), {}, buf.subspan(at, n));
  }
  return r;
}
core::Result<std::size_t> TapSerialPort::write(std::span<const std::uint8_t> bytes) {
  const core::Result<std::size_t> r = inner_.write(bytes);
  log(IoCall::serial_write, 0, result_of(r, r.ok() ? static_cast<std::int32_t>(r.value()) : 0), bytes);
  return r;
}
core::Status TapSerialPort::set_baud(std::uint32_t baud) {
  const core::Status s = inner_.set_baud(baud);
  log(IoCall::serial_set_baud, baud, encode_status(s));
  return s;
}
core::Status TapSerialPort::set_dtr(bool asserted) {
  const core::Status s = inner_.set_dtr(asserted);
  log(IoCall::serial_set_dtr, asserted ? 1 : 0, encode_status(s));
  return s;
}
core::Status TapSerialPort::set_rts(bool asserted) {
  const core::Status s = inner_.set_rts(asserted);
  log(IoCall::serial_set_rts, asserted ? 1 : 0, encode_status(s));
  return s;
}
core::Status TapSerialPort::flush_input() {
  const core::Status s = inner_.flush_input();
  log(IoCall::serial_flush_input, 0, encode_status(s));
  return s;
}

// --- SPI / I2C ---
core::Status TapBusDevice::transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) {
  const core::Status s = inner_.transfer(send, recv);
  log(IoCall::bus_transfer, static_cast<std::uint32_t>(recv.size()), encode_status(s), send,
      s.ok() ? std::span<const std::uint8_t>(recv) : std::span<const std::uint8_t>{});
  return s;
}

// --- GPIO ---
core::Result<bool> TapGpioLine::wait_edge(GpioEdge& out, core::Duration timeout) {
  const core::Result<bool> r = inner_.wait_edge(out, timeout);
  if (!r.ok()) {
    log(IoCall::gpio_edge, 0, encode_error(r.error().code()));
  } else if (r.value()) {
    log(IoCall::gpio_edge, out.rising ? 1 : 0, 0, {}, {}, out.time);  // stamped with the kernel's edge time
  }
  return r;
}
core::Result<bool> TapGpioLine::read_level() {
  const core::Result<bool> r = inner_.read_level();
  log(IoCall::gpio_level, 0, result_of(r, r.ok() && r.value() ? 1 : 0));  // the level is the result
  return r;
}

// --- HID ---
core::Result<std::size_t> TapHidDevice::read_input_report(std::span<std::uint8_t> buf, core::Duration timeout) {
  const core::Result<std::size_t> r = inner_.read_input_report(buf, timeout);
  if (!r.ok()) {
    log(IoCall::hid_input_report, 0, encode_error(r.error().code()));
  } else if (r.value() > 0) {
    log(IoCall::hid_input_report, 0, static_cast<std::int32_t>(r.value()), {}, buf.first(r.value()));
  }
  return r;
}
core::Status TapHidDevice::set_feature_report(std::span<const std::uint8_t> report) {
  const core::Status s = inner_.set_feature_report(report);
  log(IoCall::hid_set_feature, report.empty() ? 0 : report[0], encode_status(s), report);
  return s;
}
core::Result<std::size_t> TapHidDevice::get_feature_report(std::span<std::uint8_t> buf) {
  const std::uint8_t report_id = buf.empty() ? 0 : buf[0];
  const core::Result<std::size_t> r = inner_.get_feature_report(buf);
  log(IoCall::hid_get_feature, report_id, result_of(r, r.ok() ? static_cast<std::int32_t>(r.value()) : 0),
      std::span<const std::uint8_t>(&report_id, 1),
      r.ok() ? std::span<const std::uint8_t>(buf.first(std::min(r.value(), buf.size()))) : std::span<const std::uint8_t>{});
  return r;
}

// --- USB ---
core::Result<std::size_t> TapUsbDevice::control_transfer(const UsbSetup& setup, std::span<std::uint8_t> data,
                                                         core::Duration timeout) {
  // The request is logged before the call: an IN transfer overwrites `data`.
  std::array<std::uint8_t, encoding::kSetupBytes> request = encoding::setup_bytes(setup, data.size());
  const core::Result<std::size_t> r = inner_.control_transfer(setup, data, timeout);
  const std::size_t n = r.ok() ? std::min(r.value(), data.size()) : 0;
  const std::int32_t result = result_of(r, static_cast<std::int32_t>(n));
  // The request is the setup packet; the response the data stage (IN: what came back, OUT: what was sent).
  log(IoCall::usb_control, 0, result, request, setup.device_to_host() ? data.first(n) : data);
  return r;
}
core::Result<std::size_t> TapUsbDevice::endpoint_transfer(IoCall call, std::uint8_t endpoint,
                                                          std::span<std::uint8_t> data, core::Result<std::size_t> r) {
  const bool in = (endpoint & 0x80u) != 0;
  if (!r.ok()) {
    log(call, endpoint, encode_error(r.error().code()));
  } else if (!in) {
    log(call, endpoint, static_cast<std::int32_t>(r.value()), data);
  } else if (r.value() > 0) {
    log(call, endpoint, static_cast<std::int32_t>(r.value()), {}, data.first(std::min(r.value(), data.size())));
  }
  return r;
}
core::Result<std::size_t> TapUsbDevice::bulk_transfer(std::uint8_t endpoint, std::span<std::uint8_t> data,
                                                      core::Duration timeout) {
  return endpoint_transfer(IoCall::usb_bulk, endpoint, data, inner_.bulk_transfer(endpoint, data, timeout));
}
core::Result<std::size_t> TapUsbDevice::interrupt_transfer(std::uint8_t endpoint, std::span<std::uint8_t> data,
                                                           core::Duration timeout) {
  return endpoint_transfer(IoCall::usb_interrupt, endpoint, data, inner_.interrupt_transfer(endpoint, data, timeout));
}
core::Status TapUsbDevice::clear_halt(std::uint8_t endpoint) {
  const core::Status s = inner_.clear_halt(endpoint);
  log(IoCall::usb_clear_halt, endpoint, encode_status(s));
  return s;
}
core::Status TapUsbDevice::claim_interface(int interface_number) {
  const core::Status s = inner_.claim_interface(interface_number);
  log(IoCall::usb_claim_interface, static_cast<std::uint32_t>(interface_number), encode_status(s));
  return s;
}
core::Status TapUsbDevice::release_interface(int interface_number) {
  const core::Status s = inner_.release_interface(interface_number);
  log(IoCall::usb_release_interface, static_cast<std::uint32_t>(interface_number), encode_status(s));
  return s;
}
core::InitStatus TapUsbDevice::reconnect() {
  core::InitStatus s = inner_.reconnect();
  log(IoCall::usb_reconnect, 0, s.ok() ? 0 : encode_error(s.error().code));
  return s;
}

// --- CAN ---
core::Status TapCanBus::send(const CanFrame& frame) {
  const core::Status s = inner_.send(frame);
  log(IoCall::can_send, encoding::can_tag(frame), encode_status(s),
      std::span<const std::uint8_t>(frame.data.data(), std::min<std::size_t>(frame.dlc, 8)));
  return s;
}
core::Result<bool> TapCanBus::receive(CanFrame& out, core::Duration timeout) {
  const core::Result<bool> r = inner_.receive(out, timeout);
  if (!r.ok()) {
    log(IoCall::can_receive, 0, encode_error(r.error().code()));
  } else if (r.value()) {
    log(IoCall::can_receive, encoding::can_tag(out), out.dlc, {},
        std::span<const std::uint8_t>(out.data.data(), std::min<std::size_t>(out.dlc, 8)), out.time);
  }
  return r;
}
core::Status TapCanBus::set_filters(std::span<const CanFilter> filters) {
  const core::Status s = inner_.set_filters(filters);
  encoding::PackedFilters packed{};
  const std::span<const std::uint8_t> request = encoding::pack_filters(filters, packed);
  log(IoCall::can_set_filters, static_cast<std::uint32_t>(filters.size()), encode_status(s),
      request);
  return s;
}

// --- video ---
core::Result<bool> TapVideoSource::grab(VideoFrame& out, core::BufferPool& pool, core::Duration timeout) {
  const core::Result<bool> r = inner_.grab(out, pool, timeout);
  if (!r.ok()) {
    log(IoCall::video_frame, 0, encode_error(r.error().code()));
  } else if (r.value()) {
    const std::array<std::uint8_t, encoding::kFrameInfoBytes> info = encoding::frame_info(out);
    const std::span<const std::byte> pixels = pool.data(out.buffer).first(std::min(out.bytes, pool.bytes_each()));
    log(IoCall::video_frame, 0, static_cast<std::int32_t>(out.bytes), info, bytes_of(pixels));
  }
  return r;
}

}  // namespace strata::hal::io_log

#include "strata/hal/io_log/replay_devices.hpp"

#include <algorithm>
#include <array>
#include <cstring>

#include "io_encoding.hpp"

namespace strata::hal::io_log {

namespace {

// Answers a call that returns only a status.
core::Status status_call(ReplayChannel& ch, IoCall call, std::uint32_t tag, std::span<const std::uint8_t> request = {}) {
  core::Status failure;
  const IoEvent* e = ch.answer(call, tag, request, {}, &failure);
  if (e == nullptr) return failure;
  const core::Status s = decode_status(e->result);
  ch.pop_answer();
  return s;
}

// Copies a logged response into the caller's buffer.
core::Result<std::size_t> copy_response(const IoEvent& e, std::span<std::uint8_t> out) {
  if (e.result < 0) return decode_status(e.result);
  if (e.response.size() > out.size()) {
    return core::Status{core::ErrorCode::capacity_exceeded, "replay: the logged answer is larger than the driver's buffer"};
  }
  if (!e.response.empty()) std::memcpy(out.data(), e.response.data(), e.response.size());
  return e.response.size();
}

}  // namespace

// --- serial ---
core::Result<std::size_t> ReplaySerialPort::read(std::span<std::uint8_t> buf, core::Duration) {
  std::size_t n = 0;
  while (n < buf.size()) {
    const IoEvent* e = ch_.due_data();
    if (e == nullptr) break;
    if (e->result < 0) {
      if (n > 0) break;  // hand over the bytes first, the error on the next read
      const core::Status s = decode_status(e->result);
      ch_.pop_data();
      return s;
    }
    const std::size_t take = std::min(buf.size() - n, e->response.size() - consumed_);
    std::memcpy(buf.data() + n, e->response.data() + consumed_, take);
    n += take;
    consumed_ += take;
    if (consumed_ == e->response.size()) {
      ch_.pop_data();
      consumed_ = 0;
    }
  }
  return n;
}
core::Result<std::size_t> ReplaySerialPort::write(std::span<const std::uint8_t> bytes) {
  core::Status failure;
  const IoEvent* e = ch_.answer(IoCall::serial_write, 0, bytes, {}, &failure);
  if (e == nullptr) return failure;
  const std::int32_t result = e->result;
  ch_.pop_answer();
  if (result < 0) return decode_status(result);
  return static_cast<std::size_t>(result);
}
core::Status ReplaySerialPort::set_baud(std::uint32_t baud) { return status_call(ch_, IoCall::serial_set_baud, baud); }
core::Status ReplaySerialPort::set_dtr(bool asserted) { return status_call(ch_, IoCall::serial_set_dtr, asserted ? 1 : 0); }
core::Status ReplaySerialPort::set_rts(bool asserted) { return status_call(ch_, IoCall::serial_set_rts, asserted ? 1 : 0); }
core::Status ReplaySerialPort::flush_input() { return status_call(ch_, IoCall::serial_flush_input, 0); }

// --- SPI / I2C ---
core::Status ReplayBusDevice::transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) {
  core::Status failure;
  const IoEvent* e = ch_.answer(IoCall::bus_transfer, static_cast<std::uint32_t>(recv.size()), send, {}, &failure);
  if (e == nullptr) return failure;
  const core::Result<std::size_t> copied = copy_response(*e, recv);
  ch_.pop_answer();
  return copied.ok() ? core::Status::success() : copied.error();
}

// --- GPIO ---
core::Result<bool> ReplayGpioLine::wait_edge(GpioEdge& out, core::Duration) {
  const IoEvent* e = ch_.due_data();
  if (e == nullptr) return false;
  const IoEvent edge = *e;
  ch_.pop_data();
  if (edge.result < 0) return decode_status(edge.result);
  out.rising = edge.tag != 0;
  out.time = edge.time;
  return true;
}
core::Result<bool> ReplayGpioLine::read_level() {
  core::Status failure;
  const IoEvent* e = ch_.answer(IoCall::gpio_level, 0, {}, {}, &failure);
  if (e == nullptr) return failure;
  const std::int32_t level = e->result;
  ch_.pop_answer();
  if (level < 0) return decode_status(level);
  return level != 0;
}

// --- HID ---
core::Result<std::size_t> ReplayHidDevice::read_input_report(std::span<std::uint8_t> buf, core::Duration) {
  const IoEvent* e = ch_.due_data();
  if (e == nullptr) return std::size_t{0};
  const core::Result<std::size_t> copied = copy_response(*e, buf);
  ch_.pop_data();
  return copied;
}
core::Status ReplayHidDevice::set_feature_report(std::span<const std::uint8_t> report) {
  return status_call(ch_, IoCall::hid_set_feature, report.empty() ? 0 : report[0], report);
}
core::Result<std::size_t> ReplayHidDevice::get_feature_report(std::span<std::uint8_t> buf) {
  const std::uint8_t report_id = buf.empty() ? 0 : buf[0];
  core::Status failure;
  const IoEvent* e = ch_.answer(IoCall::hid_get_feature, report_id, std::span<const std::uint8_t>(&report_id, 1), {}, &failure);
  if (e == nullptr) return failure;
  const core::Result<std::size_t> copied = copy_response(*e, buf);
  ch_.pop_answer();
  return copied;
}

// --- USB ---
core::Result<std::size_t> ReplayUsbDevice::control_transfer(const UsbSetup& setup, std::span<std::uint8_t> data,
                                                            core::Duration) {
  const std::array<std::uint8_t, encoding::kSetupBytes> request = encoding::setup_bytes(setup, data.size());
  const bool in = setup.device_to_host();
  core::Status failure;
  const IoEvent* e = ch_.answer(IoCall::usb_control, 0, request, in ? std::span<const std::uint8_t>{} : data, &failure);
  if (e == nullptr) return failure;
  core::Result<std::size_t> r = in ? copy_response(*e, data)
                                   : (e->result < 0 ? core::Result<std::size_t>(decode_status(e->result))
                                                    : core::Result<std::size_t>(static_cast<std::size_t>(e->result)));
  ch_.pop_answer();
  return r;
}
core::Result<std::size_t> ReplayUsbDevice::endpoint_transfer(IoCall call, std::uint8_t endpoint, std::span<std::uint8_t> data) {
  if ((endpoint & 0x80u) != 0) {
    const IoEvent* e = ch_.due_data();
    if (e == nullptr || e->call != call || e->tag != endpoint) return std::size_t{0};  // nothing arrived yet
    const core::Result<std::size_t> copied = copy_response(*e, data);
    ch_.pop_data();
    return copied;
  }
  core::Status failure;
  const IoEvent* e = ch_.answer(call, endpoint, data, {}, &failure);
  if (e == nullptr) return failure;
  const std::int32_t result = e->result;
  ch_.pop_answer();
  if (result < 0) return decode_status(result);
  return static_cast<std::size_t>(result);
}
core::Result<std::size_t> ReplayUsbDevice::bulk_transfer(std::uint8_t endpoint, std::span<std::uint8_t> data, core::Duration) {
  return endpoint_transfer(IoCall::usb_bulk, endpoint, data);
}
core::Result<std::size_t> ReplayUsbDevice::interrupt_transfer(std::uint8_t endpoint, std::span<std::uint8_t> data,
                                                              core::Duration) {
  return endpoint_transfer(IoCall::usb_interrupt, endpoint, data);
}
core::Status ReplayUsbDevice::clear_halt(std::uint8_t endpoint) { return status_call(ch_, IoCall::usb_clear_halt, endpoint); }
core::Status ReplayUsbDevice::claim_interface(int interface_number) {
  return status_call(ch_, IoCall::usb_claim_interface, static_cast<std::uint32_t>(interface_number));
}
core::Status ReplayUsbDevice::release_interface(int interface_number) {
  return status_call(ch_, IoCall::usb_release_interface, static_cast<std::uint32_t>(interface_number));
}
core::InitStatus ReplayUsbDevice::reconnect() {
  const core::Status s = status_call(ch_, IoCall::usb_reconnect, 0);
  if (s.ok()) return core::Ok{};
  return core::InitError{s.code(), std::string(ch_.name()) + ": " + s.what()};
}

// --- CAN ---
core::Status ReplayCanBus::send(const CanFrame& frame) {
  return status_call(ch_, IoCall::can_send, encoding::can_tag(frame),
                     std::span<const std::uint8_t>(frame.data.data(), std::min<std::size_t>(frame.dlc, 8)));
}
core::Result<bool> ReplayCanBus::receive(CanFrame& out, core::Duration) {
  const IoEvent* e = ch_.due_data();
  if (e == nullptr) return false;
  const IoEvent frame = *e;
  if (frame.result < 0) {
    ch_.pop_data();
    return decode_status(frame.result);
  }
  encoding::can_from_tag(frame.tag, out);
  out.dlc = static_cast<std::uint8_t>(std::min<std::size_t>(frame.response.size(), 8));
  out.data = {};
  std::memcpy(out.data.data(), frame.response.data(), out.dlc);
  out.time = frame.time;
  ch_.pop_data();
  return true;
}
core::Status ReplayCanBus::set_filters(std::span<const CanFilter> filters) {
  encoding::PackedFilters packed{};
  const std::span<const std::uint8_t> request = encoding::pack_filters(filters, packed);
  return status_call(ch_, IoCall::can_set_filters, static_cast<std::uint32_t>(filters.size()),
                     request);
}

// --- video ---
core::Result<bool> ReplayVideoSource::grab(VideoFrame& out, core::BufferPool& pool, core::Duration) {
  const IoEvent* e = ch_.due_data();
  if (e == nullptr) return false;
  const IoEvent frame = *e;
  if (frame.result < 0) {
    ch_.pop_data();
    return decode_status(frame.result);
  }
  VideoFrame logged;
  if (!encoding::read_frame_info(frame.request, logged) || logged.format.width != format_.width ||
      logged.format.height != format_.height || logged.format.pixel_format != format_.pixel_format) {
    ch_.pop_data();
    return core::Status{core::ErrorCode::corrupt_data, "replay: a logged frame does not have the configured format"};
  }
  const core::BufferHandle buffer = pool.acquire();
  if (!buffer.valid()) {
    ++dropped_;
    ch_.pop_data();
    return false;
  }
  const std::span<std::byte> pixels = pool.data(buffer);
  const std::size_t n = std::min(pixels.size(), frame.response.size());
  std::memcpy(pixels.data(), frame.response.data(), n);
  out.buffer = buffer;
  out.bytes = n;
  out.capture_time = logged.capture_time;
  out.sequence = logged.sequence;
  out.format = format_;
  ch_.pop_data();
  return true;
}

}  // namespace strata::hal::io_log

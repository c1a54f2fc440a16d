#include "strata/hal/soft/soft_serial_port.hpp"

#include <algorithm>

namespace strata::hal::soft {

namespace {
// Bytes that may be on the wire (sent by the device, not yet arrived) on top of the receive buffer.
constexpr std::size_t kWireAllowanceBytes = 65536;
}  // namespace

SoftSerialPort::SoftSerialPort(std::string name, const core::Clock& clock, SerialEmulator& device,
                               std::uint32_t host_baud, std::size_t rx_capacity_bytes, const FaultPlan& faults)
    : name_(std::move(name)),
      clock_(clock),
      device_(device),
      host_baud_(host_baud),
      ring_(new WireByte[rx_capacity_bytes + kWireAllowanceBytes]),
      capacity_(rx_capacity_bytes),
      faults_(faults) {}

core::Duration SoftSerialPort::byte_time() const {
  // 8N1: start bit, 8 data bits, stop bit.
  const std::uint32_t baud = std::max<std::uint32_t>(device_.device_baud(), 1);
  return core::Duration::nanoseconds((10LL * 1'000'000'000LL + baud - 1) / baud);
}

std::size_t SoftSerialPort::send(std::span<const std::uint8_t> bytes, core::Timestamp send_time) {
  const std::size_t ring_size = capacity_ + kWireAllowanceBytes;
  const core::Duration per_byte = byte_time();
  const bool garbled = device_.device_baud() != host_baud_;
  std::size_t accepted = 0;
  for (std::uint8_t value : bytes) {
    // The wire carries one byte at a time: a byte starts when both it is sent and the line is free.
    const core::Timestamp start = std::max(send_time, line_free_at_);
    line_free_at_ = start + per_byte;
    if (faults_.unplugged(start)) {
      faults_.count_unplugged();
      continue;
    }
    if (!faults_.pass(&value, 1)) continue;
    if (garbled) {
      value = static_cast<std::uint8_t>((value * 167u + 0x3Bu) ^ 0xA5u);
      ++counters_.garbled;
    }
    if (count_ == ring_size) {
      ++counters_.rx_overflow;
      continue;
    }
    ring_[(first_ + count_) % ring_size] = WireByte{faults_.delivery_time(line_free_at_), value};
    ++count_;
    ++accepted;
  }
  return accepted;
}

core::Result<std::size_t> SoftSerialPort::read(std::span<std::uint8_t> buf, core::Duration /*timeout*/) {
  // Virtual time does not pass inside a call: a read returns what has arrived by now.
  const core::Timestamp now = clock_.now();
  if (faults_.unplugged(now)) {
    faults_.count_unplugged();
    return core::Status{core::ErrorCode::device_gone, "serial adapter unplugged"};
  }
  device_.produce(now, *this);
  const std::size_t ring_size = capacity_ + kWireAllowanceBytes;

  std::size_t arrived = 0;
  while (arrived < count_ && ring_[(first_ + arrived) % ring_size].arrival <= now) ++arrived;
  if (arrived > capacity_) {
    // The receive buffer was full: the later arrivals were lost, as a tty drops them.
    const std::size_t lost = arrived - capacity_;
    for (std::size_t i = capacity_; i + lost < count_; ++i) {
      ring_[(first_ + i) % ring_size] = ring_[(first_ + i + lost) % ring_size];
    }
    count_ -= lost;
    arrived = capacity_;
    counters_.rx_overflow += lost;
  }
  const std::size_t n = std::min(arrived, buf.size());
  for (std::size_t i = 0; i < n; ++i) buf[i] = ring_[(first_ + i) % ring_size].value;
  first_ = (first_ + n) % ring_size;
  count_ -= n;
  counters_.bytes_to_host += n;
  return n;
}

core::Result<std::size_t> SoftSerialPort::write(std::span<const std::uint8_t> bytes) {
  const core::Timestamp now = clock_.now();
  if (faults_.unplugged(now)) {
    faults_.count_unplugged();
    return core::Status{core::ErrorCode::device_gone, "serial adapter unplugged"};
  }
  device_.produce(now, *this);  // what the device sent before this write is already on the wire
  counters_.bytes_from_host += bytes.size();
  if (device_.device_baud() == host_baud_) {
    device_.on_host_bytes(bytes, now);
  } else {
    // The device cannot frame bytes sent at the wrong rate; it sees noise and ignores it.
    counters_.garbled += bytes.size();
  }
  return bytes.size();
}

core::Status SoftSerialPort::set_baud(std::uint32_t baud) {
  if (baud == 0) return core::Status{core::ErrorCode::invalid_argument, "baud rate 0"};
  host_baud_ = baud;
  return core::Status::success();
}

core::Status SoftSerialPort::set_dtr(bool asserted) {
  dtr_ = asserted;
  device_.on_modem_lines(dtr_, rts_, clock_.now());
  return core::Status::success();
}

core::Status SoftSerialPort::set_rts(bool asserted) {
  rts_ = asserted;
  device_.on_modem_lines(dtr_, rts_, clock_.now());
  return core::Status::success();
}

core::Status SoftSerialPort::flush_input() {
  const core::Timestamp now = clock_.now();
  device_.produce(now, *this);
  const std::size_t ring_size = capacity_ + kWireAllowanceBytes;
  while (count_ > 0 && ring_[first_].arrival <= now) {
    first_ = (first_ + 1) % ring_size;
    --count_;
  }
  return core::Status::success();
}

}  // namespace strata::hal::soft

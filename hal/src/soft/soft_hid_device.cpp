#include "strata/hal/soft/soft_hid_device.hpp"

#include <algorithm>
#include <cstring>

namespace strata::hal::soft {

SoftHidDevice::SoftHidDevice(std::string name, const core::Clock& clock, HidEmulator& device, const FaultPlan& faults)
    : name_(std::move(name)), clock_(clock), device_(device), faults_(faults) {}

bool SoftHidDevice::present(core::Timestamp now) {
  connected_ = !faults_.unplugged(now);
  if (!connected_) {
    faults_.count_unplugged();
    queue_.clear();  // hidraw's queue goes with the device
  }
  return connected_;
}

void SoftHidDevice::report(std::span<const std::uint8_t> bytes, core::Timestamp send_time) {
  if (faults_.unplugged(send_time)) return;
  Report r;
  r.size = static_cast<std::uint8_t>(std::min(bytes.size(), kMaxReportBytes));
  std::memcpy(r.bytes.data(), bytes.data(), r.size);
  if (!faults_.pass(r.bytes.data(), r.size)) return;
  r.arrival = faults_.delivery_time(send_time);
  queue_.push(r);  // a full queue overwrites the oldest report and counts it
}

core::Result<std::size_t> SoftHidDevice::read_input_report(std::span<std::uint8_t> buf, core::Duration /*timeout*/) {
  const core::Timestamp now = clock_.now();
  if (!present(now)) return core::Status{core::ErrorCode::device_gone, "HID device unplugged"};
  device_.produce_reports(now, *this);
  if (queue_.empty() || queue_.oldest().arrival > now) return std::size_t{0};
  Report r;
  (void)queue_.pop_oldest(r);
  const std::size_t n = std::min<std::size_t>(r.size, buf.size());
  std::memcpy(buf.data(), r.bytes.data(), n);
  return n;
}

core::Status SoftHidDevice::set_feature_report(std::span<const std::uint8_t> report) {
  const core::Timestamp now = clock_.now();
  if (!present(now)) return core::Status{core::ErrorCode::device_gone, "HID device unplugged"};
  return device_.set_feature(report, now);
}

core::Result<std::size_t> SoftHidDevice::get_feature_report(std::span<std::uint8_t> buf) {
  const core::Timestamp now = clock_.now();
  if (!present(now)) return core::Status{core::ErrorCode::device_gone, "HID device unplugged"};
  return device_.get_feature(buf, now);
}

}  // namespace strata::hal::soft

#include "strata/hal/soft/soft_can_bus.hpp"

#include <algorithm>

namespace strata::hal::soft {

SoftCanBus::SoftCanBus(std::string name, const core::Clock& clock, std::uint32_t bitrate, const FaultPlan& faults)
    : name_(std::move(name)), clock_(clock), bitrate_(bitrate == 0 ? 1000000 : bitrate), faults_(faults) {}

core::InitStatus SoftCanBus::attach(CanNodeEmulator& node) {
  if (!nodes_.push_back(&node)) {
    return core::InitError{core::ErrorCode::capacity_exceeded, "can " + name_ + ": more than 8 emulated nodes"};
  }
  return core::Ok{};
}

core::Duration SoftCanBus::frame_time(const CanFrame& frame) const {
  // Extended data frame: 67 bits of overhead + 8 per data byte, plus worst-case stuffing (~20 %).
  const std::int64_t bits = (frame.extended ? 67 : 47) + 8 * frame.dlc;
  const std::int64_t stuffed = bits + bits / 5;
  return core::Duration::nanoseconds(stuffed * 1'000'000'000LL / bitrate_);
}

bool SoftCanBus::passes_filters(const CanFrame& frame) const {
  if (filters_.empty()) return true;
  for (const CanFilter& f : filters_) {
    if (f.extended == frame.extended && (frame.id & f.mask) == (f.id & f.mask)) return true;
  }
  return false;
}

void SoftCanBus::transmit(const CanFrame& frame, core::Timestamp send_time) {
  if (!staged_.push_back(Staged{frame, send_time})) ++counters_.stage_overflow;
}

void SoftCanBus::deliver(const CanFrame& frame, core::Timestamp send_time) {
  const core::Timestamp start = std::max(send_time, bus_free_at_);
  bus_free_at_ = start + frame_time(frame);
  if (faults_.unplugged(start)) {
    faults_.count_unplugged();
    return;
  }
  CanFrame delivered = frame;
  delivered.dlc = std::min<std::uint8_t>(frame.dlc, 8);
  // A corrupted frame fails its CRC on a real bus and never reaches the socket: modelled as lost
  // (a flipped bit in the probe byte means "corrupted").
  std::uint8_t probe = 0;
  if (!faults_.pass(&probe, 1) || probe != 0) return;
  if (!passes_filters(delivered)) {
    ++counters_.filtered_out;
    return;
  }
  delivered.time = faults_.delivery_time(bus_free_at_);
  if (rx_.full()) ++counters_.rx_overflow;
  rx_.push(delivered);
}

core::Status SoftCanBus::send(const CanFrame& frame) {
  const core::Timestamp now = clock_.now();
  if (frame.dlc > 8) return core::Status{core::ErrorCode::invalid_argument, "CAN frame longer than 8 bytes"};
  if (faults_.unplugged(now)) {
    faults_.count_unplugged();
    return core::Status{core::ErrorCode::device_gone, "CAN interface down"};
  }
  const core::Timestamp start = std::max(now, bus_free_at_);
  bus_free_at_ = start + frame_time(frame);
  ++counters_.sent;
  for (CanNodeEmulator* node : nodes_) node->on_frame(frame, bus_free_at_);
  return core::Status::success();
}

core::Result<bool> SoftCanBus::receive(CanFrame& out, core::Duration /*timeout*/) {
  const core::Timestamp now = clock_.now();
  for (CanNodeEmulator* node : nodes_) node->produce_frames(now, *this);
  // Insertion sort: stable, in place (std::stable_sort may allocate), and the batch is small.
  for (std::size_t i = 1; i < staged_.size(); ++i) {
    for (std::size_t j = i; j > 0 && staged_[j].send_time < staged_[j - 1].send_time; --j) {
      std::swap(staged_[j], staged_[j - 1]);
    }
  }
  for (const Staged& s : staged_) deliver(s.frame, s.send_time);
  staged_.clear();
  if (rx_.empty() || rx_.oldest().time > now) return false;
  ++counters_.received;
  return rx_.pop_oldest(out);
}

core::Status SoftCanBus::set_filters(std::span<const CanFilter> filters) {
  if (filters.size() > kMaxFilters) return core::Status{core::ErrorCode::capacity_exceeded, "more than 16 CAN filters"};
  filters_.clear();
  for (const CanFilter& f : filters) (void)filters_.push_back(f);
  return core::Status::success();
}

}  // namespace strata::hal::soft

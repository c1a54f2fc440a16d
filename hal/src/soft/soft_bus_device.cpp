#include "strata/hal/soft/soft_bus_device.hpp"

namespace strata::hal::soft {

namespace {

core::Status run_with_faults(FaultInjector& faults, SoftBusCounters& counters, const core::Clock& clock,
                             std::span<std::uint8_t> readback, auto&& do_transfer) {
  const core::Timestamp now = clock.now();
  ++counters.transactions;
  if (faults.unplugged(now)) {
    faults.count_unplugged();
    ++counters.failed;
    return core::Status{core::ErrorCode::device_gone, "no response from the chip"};
  }
  if (!faults.pass(nullptr, 0)) {
    ++counters.failed;
    return core::Status{core::ErrorCode::io_error, "bus transfer failed"};
  }
  const core::Status s = do_transfer(now);
  if (!s.ok()) {
    ++counters.failed;
    return s;
  }
  faults.pass(readback.data(), readback.size());  // a noisy line flips a bit in what was read
  return s;
}

}  // namespace

SoftSpiDevice::SoftSpiDevice(std::string name, const core::Clock& clock, BusEmulator& chip, const FaultPlan& faults)
    : name_(std::move(name)), clock_(clock), chip_(chip), faults_(faults) {}

core::Status SoftSpiDevice::transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) {
  return run_with_faults(faults_, counters_, clock_, recv,
                         [&](core::Timestamp now) { return chip_.transaction(send, recv, now); });
}

core::Status SoftSpiDevice::transfer_fullduplex(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
  if (tx.size() != rx.size()) return core::Status{core::ErrorCode::invalid_argument, "full-duplex spans differ"};
  return run_with_faults(faults_, counters_, clock_, rx,
                         [&](core::Timestamp now) { return chip_.full_duplex(tx, rx, now); });
}

SoftI2cDevice::SoftI2cDevice(std::string name, std::uint8_t address, const core::Clock& clock, BusEmulator& chip,
                             const FaultPlan& faults)
    : name_(std::move(name)), address_(address), clock_(clock), chip_(chip), faults_(faults) {}

core::Status SoftI2cDevice::transfer(std::span<const std::uint8_t> send, std::span<std::uint8_t> recv) {
  return run_with_faults(faults_, counters_, clock_, recv,
                         [&](core::Timestamp now) { return chip_.transaction(send, recv, now); });
}

}  // namespace strata::hal::soft

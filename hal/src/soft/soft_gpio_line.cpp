#include "strata/hal/soft/soft_gpio_line.hpp"

namespace strata::hal::soft {

SoftGpioLine::SoftGpioLine(std::string name, const core::Clock& clock, GpioEmulator& pin, GpioEdgeKind edge_kinds,
                           const FaultPlan& faults)
    : name_(std::move(name)), clock_(clock), pin_(pin), kinds_(edge_kinds), faults_(faults) {}

void SoftGpioLine::edge(bool rising, core::Timestamp time) {
  if (kinds_ == GpioEdgeKind::rising && !rising) return;
  if (kinds_ == GpioEdgeKind::falling && rising) return;
  if (faults_.unplugged(time)) {
    faults_.count_unplugged();
    return;
  }
  if (!faults_.pass(nullptr, 0)) return;  // a missed interrupt
  // The kernel stamps the edge in its interrupt handler: extra latency delays delivery, not the stamp.
  pending_.push(GpioEdge{rising, time});
}

core::Result<bool> SoftGpioLine::wait_edge(GpioEdge& out, core::Duration /*timeout*/) {
  const core::Timestamp now = clock_.now();
  pin_.produce_edges(now, *this);
  if (pending_.empty()) return false;
  if (faults_.delivery_time(pending_.oldest().time) > now) return false;
  return pending_.pop_oldest(out);
}

core::Result<bool> SoftGpioLine::read_level() { return pin_.level(clock_.now()); }

}  // namespace strata::hal::soft

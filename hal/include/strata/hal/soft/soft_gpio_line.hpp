#pragma once
// A GPIO input whose edges come from an emulator (e.g. a chip's interrupt pin), stamped with virtual
// time as the kernel would stamp them. The kernel's event buffer is finite: overflow loses edges.
#include <cstdint>
#include <string>

#include "strata/core/clock.hpp"
#include "strata/core/ring_buffer.hpp"
#include "strata/hal/gpio_line.hpp"
#include "strata/hal/soft/fault_injector.hpp"

namespace strata::hal::soft {

class GpioEdgeSink {
 public:
  virtual ~GpioEdgeSink() = default;
  virtual void edge(bool rising, core::Timestamp time) = 0;
};

class GpioEmulator {
 public:
  virtual ~GpioEmulator() = default;
  // Emits every edge up to `now`, in time order.
  virtual void produce_edges(core::Timestamp now, GpioEdgeSink& sink) = 0;
  virtual bool level(core::Timestamp now) const = 0;
};

class SoftGpioLine final : public GpioLine, private GpioEdgeSink {
 public:
  // edge_kinds filters like the kernel's line request; a dropped edge models a missed interrupt.
  SoftGpioLine(std::string name, const core::Clock& clock, GpioEmulator& pin, GpioEdgeKind edge_kinds,
               const FaultPlan& faults = {});
  std::string_view name() const override { return name_; }
  core::Result<bool> wait_edge(GpioEdge& out, core::Duration timeout) override;
  core::Result<bool> read_level() override;
  std::uint64_t overflowed_edges() const { return pending_.overwritten(); }
  const FaultCounters& fault_counters() const { return faults_.counters(); }

 private:
  void edge(bool rising, core::Timestamp time) override;

  std::string name_;
  const core::Clock& clock_;
  GpioEmulator& pin_;
  GpioEdgeKind kinds_;
  FaultInjector faults_;
  core::RingBuffer<GpioEdge, 16> pending_;  // the kernel keeps 16 events per line (gpiolib)
};

}  // namespace strata::hal::soft

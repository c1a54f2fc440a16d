#pragma once
// A virtual CAN bus: the host and any number of emulated nodes (e.g. a DroneCAN gimbal). Frames the
// host sends reach every node; frames the nodes send are paced at the bus bit rate, filtered like
// SocketCAN's CAN_RAW_FILTER and stamped with their arrival time.
#include <cstdint>
#include <string>

#include "strata/core/clock.hpp"
#include "strata/core/ring_buffer.hpp"
#include "strata/core/static_vector.hpp"
#include "strata/hal/can_bus.hpp"
#include "strata/hal/soft/fault_injector.hpp"

namespace strata::hal::soft {

class CanFrameSink {
 public:
  virtual ~CanFrameSink() = default;
  virtual void transmit(const CanFrame& frame, core::Timestamp send_time) = 0;
};

class CanNodeEmulator {
 public:
  virtual ~CanNodeEmulator() = default;
  virtual void on_frame(const CanFrame& frame, core::Timestamp now) = 0;
  // Emits every frame the node sends up to `now`, in time order.
  virtual void produce_frames(core::Timestamp now, CanFrameSink& bus) = 0;
};

struct SoftCanCounters {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t filtered_out = 0;
  std::uint64_t rx_overflow = 0;  // the socket's receive queue overflowed
  std::uint64_t stage_overflow = 0;  // nodes sent more in one poll than the bus could stage
};

class SoftCanBus final : public CanBus, private CanFrameSink {
 public:
  static constexpr std::size_t kMaxNodes = 8;
  static constexpr std::size_t kMaxFilters = 16;
  static constexpr std::size_t kRxQueueFrames = 256;

  SoftCanBus(std::string name, const core::Clock& clock, std::uint32_t bitrate = 1000000,
             const FaultPlan& faults = {});
  // Start-up only.
  core::InitStatus attach(CanNodeEmulator& node);

  std::string_view name() const override { return name_; }
  core::Status send(const CanFrame& frame) override;
  core::Result<bool> receive(CanFrame& out, core::Duration timeout) override;
  core::Status set_filters(std::span<const CanFilter> filters) override;
  const SoftCanCounters& counters() const { return counters_; }
  const FaultCounters& fault_counters() const { return faults_.counters(); }

 private:
  // Nodes' frames are staged, then put on the bus in send-time order, so several nodes interleave
  // as their timing says rather than in the order they were asked.
  void transmit(const CanFrame& frame, core::Timestamp send_time) override;
  void deliver(const CanFrame& frame, core::Timestamp send_time);
  bool passes_filters(const CanFrame& frame) const;
  core::Duration frame_time(const CanFrame& frame) const;

  std::string name_;
  const core::Clock& clock_;
  std::uint32_t bitrate_;
  FaultInjector faults_;
  core::StaticVector<CanNodeEmulator*, kMaxNodes> nodes_;
  core::StaticVector<CanFilter, kMaxFilters> filters_;
  core::RingBuffer<CanFrame, kRxQueueFrames> rx_;
  struct Staged {
    CanFrame frame;
    core::Timestamp send_time;
  };
  core::StaticVector<Staged, kRxQueueFrames> staged_;
  core::Timestamp bus_free_at_{};
  SoftCanCounters counters_;
};

}  // namespace strata::hal::soft

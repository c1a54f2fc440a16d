#pragma once
// u-blox receiver over a serial line: reads what has arrived on each step, decodes UBX frames and
// publishes every NAV-PVT solution, with its fix quality and accuracy, into a fixed queue. Declares
// the receiver lost when no solution arrives for `stale_after`, and counts every error it meets.
#include <atomic>
#include <cstdint>
#include <string>

#include "strata/core/clock.hpp"
#include "strata/core/spsc_queue.hpp"
#include "strata/core/task.hpp"
#include "strata/drivers/gnss/ubx_decoder.hpp"
#include "strata/drivers/gnss/ubx_protocol.hpp"
#include "strata/hal/serial_port.hpp"

namespace strata::drivers::gnss {

struct GnssFix {
  core::Timestamp time;      // host time the solution's last byte was read
  NavPvt pvt;
  std::uint32_t errors = 0;  // the driver's error total when it was published (health in band)
};

struct GnssStats {
  std::uint64_t fixes = 0;            // solutions published
  std::uint64_t queue_drops = 0;      // solutions lost because the consumer fell behind
  std::uint64_t checksum_errors = 0;
  std::uint64_t discarded_bytes = 0;
  std::uint64_t oversize_frames = 0;
  std::uint64_t parse_errors = 0;     // NAV-PVT with a bad length or out-of-range field
  std::uint64_t read_errors = 0;
  std::uint64_t outages = 0;          // times the receiver went silent for stale_after
  bool connected = false;
  std::uint64_t errors() const { return checksum_errors + oversize_frames + parse_errors + read_errors; }
};

class GnssDriver final : public core::Task, private UbxFrameSink {
 public:
  static constexpr std::size_t kQueueCapacity = 32;
  using Queue = core::SpscQueue<GnssFix, kQueueCapacity>;

  GnssDriver(std::string name, hal::SerialPort& port, core::Duration stale_after = core::Duration::seconds(2));

  std::string_view name() const override { return name_; }
  void step(core::Timestamp now) override;
  Queue& fixes() { return queue_; }
  // Safe to call from any thread.
  GnssStats stats() const;

 private:
  void on_frame(const UbxFrame& frame) override;
  void store_counters();

  std::string name_;
  hal::SerialPort& port_;
  core::Duration stale_after_;
  UbxDecoder decoder_;
  Queue queue_;
  core::Timestamp now_{};
  core::Timestamp last_fix_{};
  bool ever_fixed_ = false;
  bool silent_ = false;
  std::uint64_t parse_errors_ = 0, read_errors_ = 0, outages_ = 0, fixes_ = 0;
  // Snapshot for other threads, written after each step.
  std::atomic<std::uint64_t> a_fixes_{0}, a_checksum_{0}, a_discarded_{0}, a_oversize_{0}, a_parse_{0}, a_read_{0},
      a_outages_{0};
  std::atomic<bool> a_connected_{false};
};

}  // namespace strata::drivers::gnss

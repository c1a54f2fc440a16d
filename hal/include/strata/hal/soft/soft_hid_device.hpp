#pragma once
// A HID device emulator (e.g. the D435i's IMU): input reports stream with virtual-time arrival and
// wait in a fixed queue like hidraw's; feature reports reach the emulator directly.
#include <array>
#include <cstdint>
#include <string>

#include "strata/core/clock.hpp"
#include "strata/core/ring_buffer.hpp"
#include "strata/hal/hid_device.hpp"
#include "strata/hal/soft/fault_injector.hpp"

namespace strata::hal::soft {

class HidReportSink {
 public:
  virtual ~HidReportSink() = default;
  virtual void report(std::span<const std::uint8_t> bytes, core::Timestamp send_time) = 0;
};

class HidEmulator {
 public:
  virtual ~HidEmulator() = default;
  virtual void produce_reports(core::Timestamp now, HidReportSink& sink) = 0;
  virtual core::Status set_feature(std::span<const std::uint8_t> report, core::Timestamp now) = 0;
  virtual core::Result<std::size_t> get_feature(std::span<std::uint8_t> buf, core::Timestamp now) = 0;
};

class SoftHidDevice final : public HidDevice, private HidReportSink {
 public:
  static constexpr std::size_t kMaxReportBytes = 64;
  static constexpr std::size_t kQueueReports = 64;  // hidraw's per-reader queue

  SoftHidDevice(std::string name, const core::Clock& clock, HidEmulator& device, const FaultPlan& faults = {});
  std::string_view name() const override { return name_; }
  core::Result<std::size_t> read_input_report(std::span<std::uint8_t> buf, core::Duration timeout) override;
  core::Status set_feature_report(std::span<const std::uint8_t> report) override;
  core::Result<std::size_t> get_feature_report(std::span<std::uint8_t> buf) override;
  bool connected() const override { return connected_; }
  std::uint64_t queue_overflows() const { return queue_.overwritten(); }
  const FaultCounters& fault_counters() const { return faults_.counters(); }

 private:
  void report(std::span<const std::uint8_t> bytes, core::Timestamp send_time) override;
  bool present(core::Timestamp now);

  struct Report {
    core::Timestamp arrival;
    std::uint8_t size = 0;
    std::array<std::uint8_t, kMaxReportBytes> bytes{};
  };
  std::string name_;
  const core::Clock& clock_;
  HidEmulator& device_;
  FaultInjector faults_;
  bool connected_ = true;
  core::RingBuffer<Report, kQueueReports> queue_;
};

}  // namespace strata::hal::soft

#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "strata/hal/soft/soft_hid_device.hpp"
#include "strata/hal/soft/soft_usb_device.hpp"

namespace strata::hal::soft {
namespace {

using namespace core::literals;

class VendorDevice final : public UsbEmulator {
 public:
  std::uint8_t last_request = 0;
  int reenumerations = 0;
  core::Result<std::size_t> control(const UsbSetup& setup, std::span<std::uint8_t> data, core::Timestamp) override {
    last_request = setup.request;
    if (setup.device_to_host()) {
      for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i);
    }
    return data.size();
  }
  core::Result<std::size_t> bulk(std::uint8_t, std::span<std::uint8_t> data, core::Timestamp) override {
    std::memset(data.data(), 0x42, data.size());
    return data.size();
  }
  core::Result<std::size_t> interrupt(std::uint8_t, std::span<std::uint8_t>, core::Timestamp) override {
    return core::Status{core::ErrorCode::unsupported, "no interrupt endpoint"};
  }
  void on_reenumerated(core::Timestamp) override { ++reenumerations; }
};

TEST(SoftUsbDevice, TransfersReachTheEmulator) {
  core::SimulatedClock clock;
  VendorDevice dev;
  SoftUsbDevice usb("soft:8086:0b3a", clock, dev);
  ASSERT_TRUE(usb.claim_interface(0).ok());
  std::array<std::uint8_t, 26> probe{};
  const auto r = usb.control_transfer(UsbSetup{0xA1, 0x81, 0x0100, 0x0001}, probe, 100_ms);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value(), 26u);
  EXPECT_EQ(probe[25], 25);
  EXPECT_EQ(dev.last_request, 0x81);
  std::array<std::uint8_t, 64> bulk{};
  ASSERT_EQ(usb.bulk_transfer(0x82, bulk, 100_ms).value(), 64u);
  EXPECT_EQ(bulk[63], 0x42);
  EXPECT_FALSE(usb.interrupt_transfer(0x83, bulk, 1_ms).ok());
}

TEST(SoftUsbDevice, UnplugThenReconnect) {
  core::SimulatedClock clock;
  VendorDevice dev;
  FaultPlan plan;
  ASSERT_TRUE(plan.unplugs.push_back(TimeWindow{core::Timestamp{} + 1_s, core::Timestamp{} + 2_s}));
  SoftUsbDevice usb("soft:d435i", clock, dev, plan);
  std::array<std::uint8_t, 8> buf{};
  EXPECT_TRUE(usb.bulk_transfer(0x82, buf, 1_ms).ok());
  clock.advance_to(core::Timestamp{} + 1500_ms);
  const auto gone = usb.bulk_transfer(0x82, buf, 1_ms);
  ASSERT_FALSE(gone.ok());
  EXPECT_EQ(gone.error().code(), core::ErrorCode::device_gone);
  EXPECT_FALSE(usb.connected());
  EXPECT_FALSE(usb.reconnect().ok());  // still unplugged
  clock.advance_to(core::Timestamp{} + 2500_ms);
  EXPECT_FALSE(usb.bulk_transfer(0x82, buf, 1_ms).ok());  // stays gone until reconnect
  ASSERT_TRUE(usb.reconnect().ok());
  EXPECT_TRUE(usb.connected());
  EXPECT_EQ(dev.reenumerations, 1);
  EXPECT_TRUE(usb.bulk_transfer(0x82, buf, 1_ms).ok());
}

// A 200 Hz IMU over HID: one 32-byte report every 5 ms.
class ImuHid final : public HidEmulator {
 public:
  bool enabled = false;
  void produce_reports(core::Timestamp now, HidReportSink& sink) override {
    while (enabled && next_ <= now) {
      std::array<std::uint8_t, 32> r{};
      r[0] = 1;
      r[1] = seq_++;
      sink.report(r, next_);
      next_ += 5_ms;
    }
  }
  core::Status set_feature(std::span<const std::uint8_t> report, core::Timestamp now) override {
    enabled = report.size() > 1 && report[1] != 0;
    next_ = now + 5_ms;
    return core::Status::success();
  }
  core::Result<std::size_t> get_feature(std::span<std::uint8_t> buf, core::Timestamp) override {
    buf[1] = enabled ? 1 : 0;
    return std::size_t{2};
  }

 private:
  core::Timestamp next_{};
  std::uint8_t seq_ = 0;
};

TEST(SoftHidDevice, StreamsReportsAfterFeatureEnable) {
  core::SimulatedClock clock;
  ImuHid imu;
  SoftHidDevice hid("soft:hid", clock, imu);
  const std::array<std::uint8_t, 2> enable{0x02, 0x01};
  ASSERT_TRUE(hid.set_feature_report(enable).ok());
  std::array<std::uint8_t, 2> state{0x02, 0};
  ASSERT_EQ(hid.get_feature_report(state).value(), 2u);
  EXPECT_EQ(state[1], 1);
  std::array<std::uint8_t, 64> buf{};
  int reports = 0;
  for (int ms = 1; ms <= 100; ++ms) {
    clock.advance_to(core::Timestamp{} + core::Duration::milliseconds(ms));
    while (hid.read_input_report(buf, 0_ms).value() == 32u) {
      EXPECT_EQ(buf[1], reports);
      ++reports;
    }
  }
  EXPECT_EQ(reports, 20);
}

TEST(SoftHidDevice, QueueOverflowAndUnplugAreReported) {
  core::SimulatedClock clock;
  ImuHid imu;
  FaultPlan plan;
  ASSERT_TRUE(plan.unplugs.push_back(TimeWindow{core::Timestamp{} + 1_s, core::Timestamp{} + 3_s}));
  SoftHidDevice hid("soft:hid", clock, imu, plan);
  const std::array<std::uint8_t, 2> enable{0x02, 0x01};
  ASSERT_TRUE(hid.set_feature_report(enable).ok());
  clock.advance_to(core::Timestamp{} + 500_ms);  // 100 reports, the queue holds 64
  std::array<std::uint8_t, 64> buf{};
  ASSERT_EQ(hid.read_input_report(buf, 0_ms).value(), 32u);
  EXPECT_EQ(hid.queue_overflows(), 36u);
  clock.advance_to(core::Timestamp{} + 1500_ms);
  const auto gone = hid.read_input_report(buf, 0_ms);
  ASSERT_FALSE(gone.ok());
  EXPECT_EQ(gone.error().code(), core::ErrorCode::device_gone);
  EXPECT_FALSE(hid.connected());
}

}  // namespace
}  // namespace strata::hal::soft

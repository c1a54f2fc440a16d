// Any bytes as a device log's events (each a DeviceIo payload as the log feed decodes it) replayed
// into the replay devices: the queue's ring, the decoding of logged results and the devices'
// copying must hold whatever the sizes, calls, tags and results, with nothing read out of bounds.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/clock.hpp"
#include "strata/hal/io_log/replay_devices.hpp"

namespace {

namespace io = strata::hal::io_log;
namespace ros2 = strata::core::ros2;

// Decodes length-prefixed DeviceIo payloads from the input, one per fill.
class BytesFeed final : public io::IoFeed {
 public:
  BytesFeed(std::span<const std::uint8_t> in, io::ReplayChannel& channel) : in_(in), channel_(channel) {}
  void fill_until(strata::core::Timestamp t) override { fill_next(t); }
  bool fill_next(strata::core::Timestamp) override {
    if (in_.size() < 2) return false;
    const std::size_t n = std::min<std::size_t>(in_.size() - 2, static_cast<std::size_t>(in_[0] | (in_[1] << 8)));
    const std::span<const std::uint8_t> payload = in_.subspan(2, n);
    in_ = in_.subspan(2 + n);
    ros2::DeviceIo msg;
    ros2::DecodeScratch scratch({});
    if (!ros2::decode(payload, msg, scratch).ok() || !io::is_known(msg.call)) return true;
    channel_.deliver(io::IoEvent{ros2::from_ros_time(msg.stamp), static_cast<io::IoCall>(msg.call), msg.tag,
                                 msg.result, msg.request, msg.response});
    return true;
  }

 private:
  std::span<const std::uint8_t> in_;
  io::ReplayChannel& channel_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::core::SimulatedClock clock;
  struct Forward final : io::IoFeed {
    io::IoFeed* to = nullptr;
    void fill_until(strata::core::Timestamp t) override { to->fill_until(t); }
    bool fill_next(strata::core::Timestamp limit) override { return to->fill_next(limit); }
  } forward;
  io::ReplayChannel channel("fuzz", clock, forward);
  if (!channel.init(4096, 4096).ok()) __builtin_trap();
  BytesFeed feed(std::span(data, size), channel);
  forward.to = &feed;

  io::ReplaySerialPort serial(channel);
  io::ReplayBusDevice bus(channel, 0x80);
  io::ReplayUsbDevice usb(channel);
  io::ReplayCanBus can(channel);
  io::ReplayHidDevice hid(channel);
  std::array<std::uint8_t, 512> buf{};
  for (int step = 0; step < 64; ++step) {
    clock.advance_to(strata::core::Timestamp{static_cast<std::int64_t>(step) * 1'000'000'000LL});
    (void)serial.read(buf, {});
    (void)bus.transfer(std::span<const std::uint8_t>(buf.data(), 1), std::span<std::uint8_t>(buf.data(), 8));
    (void)usb.bulk_transfer(0x82, buf, {});
    (void)usb.control_transfer(strata::hal::UsbSetup{0xA1, 0x81, 0x0100, 0}, std::span<std::uint8_t>(buf.data(), 34), {});
    strata::hal::CanFrame frame;
    (void)can.receive(frame, {});
    (void)hid.read_input_report(std::span<std::uint8_t>(buf.data(), 64), {});
  }
  return 0;
}

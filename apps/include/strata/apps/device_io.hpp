#pragma once
// The device channels in a device factory (start-up only): with a recording that logs device traffic
// (record.device_io), each HAL interface is wrapped in a recording tap that logs every call to
// /<device>/io/<interface>; on the replay backend the factory builds its interfaces from the log
// instead of opening hardware or emulators. Either way the driver gets the interface it expects.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "strata/apps/config.hpp"
#include "strata/apps/device_runtime.hpp"
#include "strata/hal/bus_device.hpp"
#include "strata/hal/can_bus.hpp"
#include "strata/hal/gpio_line.hpp"
#include "strata/hal/hid_device.hpp"
#include "strata/hal/serial_port.hpp"
#include "strata/hal/usb_device.hpp"
#include "strata/hal/video_source.hpp"

namespace strata::apps {

// What one interface's traffic needs. Recording: `slots` slots of `slot_bytes` (one call each, a
// serial read split to fit), and for interfaces that also carry whole frames (a UVC payload) a second
// stream of `large_slots` slots of `large_slot_bytes` for the calls too big for the first, so that a
// burst of small calls (start-up) does not need frame-sized slots. Replay: queues as large as both.
struct IoBudget {
  std::size_t slots = 64;
  std::size_t slot_bytes = 1024;
  std::size_t large_slots = 0;
  std::size_t large_slot_bytes = 0;
  std::size_t bytes() const { return slots * slot_bytes + large_slots * large_slot_bytes; }
};

class DeviceIo {
 public:
  DeviceIo(const DeviceConfig& config, const DeviceContext& context) : config_(config), context_(context) {}

  bool replaying() const { return context_.backend == Backend::replay; }
  // Replay: whether the log has this interface's channel (optional lines were not always configured).
  bool logged(std::string_view iface) const;

  // Recording with device traffic: `inner` behind a tap. Otherwise (or a null inner) `inner` itself.
  core::InitResult<std::unique_ptr<hal::SerialPort>> tap(std::unique_ptr<hal::SerialPort> inner, std::string_view iface, IoBudget budget);
  // read_flag: 0x80 for SPI, 0 for I2C (the inner device's own).
  core::InitResult<std::unique_ptr<hal::BusDevice>> tap(std::unique_ptr<hal::BusDevice> inner, std::uint8_t read_flag,
                                                       std::string_view iface, IoBudget budget);
  core::InitResult<std::unique_ptr<hal::GpioLine>> tap(std::unique_ptr<hal::GpioLine> inner, std::string_view iface, IoBudget budget);
  core::InitResult<std::unique_ptr<hal::HidDevice>> tap(std::unique_ptr<hal::HidDevice> inner, std::string_view iface, IoBudget budget);
  core::InitResult<std::unique_ptr<hal::UsbDevice>> tap(std::unique_ptr<hal::UsbDevice> inner, std::string_view iface, IoBudget budget);
  core::InitResult<std::unique_ptr<hal::CanBus>> tap(std::unique_ptr<hal::CanBus> inner, std::string_view iface, IoBudget budget);
  core::InitResult<std::unique_ptr<hal::VideoSource>> tap(std::unique_ptr<hal::VideoSource> inner, std::string_view iface, IoBudget budget);

  // Replay backend: the interface answering from the log's /<device>/io/<iface> (the log states how
  // much replay must buffer for it).
  core::InitResult<std::unique_ptr<hal::SerialPort>> replay_serial(std::string_view iface);
  core::InitResult<std::unique_ptr<hal::BusDevice>> replay_bus(std::string_view iface, std::uint8_t read_flag);
  core::InitResult<std::unique_ptr<hal::GpioLine>> replay_gpio(std::string_view iface);
  core::InitResult<std::unique_ptr<hal::HidDevice>> replay_hid(std::string_view iface);
  core::InitResult<std::unique_ptr<hal::UsbDevice>> replay_usb(std::string_view iface);
  core::InitResult<std::unique_ptr<hal::CanBus>> replay_can(std::string_view iface);
  core::InitResult<std::unique_ptr<hal::VideoSource>> replay_video(std::string_view iface, const hal::VideoFormat& format);

 private:
  template <typename TapT, typename Interface, typename... Extra>
  core::InitResult<std::unique_ptr<Interface>> wrap(std::unique_ptr<Interface> inner, std::string_view iface,
                                                    IoBudget budget, Extra... extra);
  template <typename ReplayT, typename Interface, typename... Extra>
  core::InitResult<std::unique_ptr<Interface>> replay(std::string_view iface, Extra... extra);

  const DeviceConfig& config_;
  const DeviceContext& context_;
};

}  // namespace strata::apps

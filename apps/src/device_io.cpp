#include "strata/apps/device_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "strata/apps/recorder.hpp"
#include "strata/apps/replay_session.hpp"
#include "strata/hal/io_log/replay_devices.hpp"
#include "strata/hal/io_log/tap_devices.hpp"

namespace strata::apps {

namespace {

namespace io = hal::io_log;

// Room in a slot for the message around the call's bytes (CDR header, stamp, fields, lengths).
constexpr std::size_t kMessageOverheadBytes = 64;

// A tap's sink: each call becomes one strata_msgs/msg/DeviceIo in the interface's record stream, or
// in its stream of large slots when it does not fit a small one.
class IoRecordSink final : public io::IoSink {
 public:
  IoRecordSink(RecordStream& stream, RecordStream* large, std::uint16_t channel, const IoBudget& budget)
      : stream_(stream),
        large_(large),
        channel_(channel),
        small_payload_(budget.slot_bytes - kMessageOverheadBytes),
        max_payload_(std::max(budget.slot_bytes, budget.large_slot_bytes) - kMessageOverheadBytes) {}
  void on_io(const io::IoEvent& e) override {
    const core::ros2::DeviceIo msg{core::ros2::to_ros_time(e.time), static_cast<std::uint8_t>(e.call), e.tag,
                                   e.result, e.request, e.response};
    const bool large = large_ != nullptr && e.request.size() + e.response.size() > small_payload_;
    (large ? *large_ : stream_).record(channel_, e.time, msg);
  }
  std::size_t max_payload_bytes() const override { return max_payload_; }

 private:
  RecordStream& stream_;
  RecordStream* large_;
  std::uint16_t channel_;
  std::size_t small_payload_;
  std::size_t max_payload_;
};

// What a tap owns: the interface it wraps and its sink (a base, so they exist before the tap).
template <typename Interface>
struct TapParts {
  std::unique_ptr<Interface> owned_inner;
  std::unique_ptr<IoRecordSink> owned_sink;
};

template <typename TapT, typename Interface>
class OwningTap final : private TapParts<Interface>, public TapT {
 public:
  template <typename... Extra>
  OwningTap(std::unique_ptr<Interface> inner, std::unique_ptr<IoRecordSink> sink, const core::Clock& clock, Extra... extra)
      : TapParts<Interface>{std::move(inner), std::move(sink)},
        TapT(*this->owned_inner, extra..., clock, *this->owned_sink) {}
};

std::string flow_yaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

}  // namespace

template <typename TapT, typename Interface, typename... Extra>
core::InitResult<std::unique_ptr<Interface>> DeviceIo::wrap(std::unique_ptr<Interface> inner, std::string_view iface,
                                                            IoBudget budget, Extra... extra) {
  Recorder* recorder = context_.recorder;
  if (!inner || recorder == nullptr || !recorder->config().device_io) return inner;
  namespace keys = device_channel_keys;
  const std::string topic = device_io_topic(config_.name, iface);
  const std::string stream_name = config_.name + ".io." + std::string(iface);
  STRATA_TRY(stream, recorder->add_stream(stream_name, budget.slots, budget.slot_bytes));
  RecordStream* large = nullptr;
  if (budget.large_slots > 0) {
    STRATA_TRY(large_stream, recorder->add_stream(stream_name + ".large", budget.large_slots, budget.large_slot_bytes));
    large = large_stream;
  }
  STRATA_TRY(channel, recorder->add_channel<core::ros2::DeviceIo>(
                          topic, Recorder::Metadata{{keys::kDevice, config_.name},
                                                    {keys::kKind, config_.kind},
                                                    {keys::kInterface, std::string(iface)},
                                                    {keys::kSettings, flow_yaml(config_.settings)},
                                                    {keys::kClockStart, std::to_string(context_.clock->now().ns)},
                                                    {keys::kQueueBytes, std::to_string(budget.bytes())}}));
  auto sink = std::make_unique<IoRecordSink>(*stream, large, channel, budget);
  return std::unique_ptr<Interface>(
      new OwningTap<TapT, Interface>(std::move(inner), std::move(sink), *context_.clock, extra...));
}

template <typename ReplayT, typename Interface, typename... Extra>
core::InitResult<std::unique_ptr<Interface>> DeviceIo::replay(std::string_view iface, Extra... extra) {
  if (context_.replay == nullptr) {
    return core::InitError{core::ErrorCode::config_error, config_.kind + " " + config_.name + ": replay without a log"};
  }
  auto channel = context_.replay->channel(config_.name, iface);
  if (!channel.ok()) {
    return core::InitError{channel.error().code, config_.kind + " " + config_.name + ": " + channel.error().message};
  }
  return std::unique_ptr<Interface>(new ReplayT(*channel.value(), extra...));
}

bool DeviceIo::logged(std::string_view iface) const {
  if (context_.replay == nullptr) return false;
  const std::string topic = device_io_topic(config_.name, iface);
  for (const std::string& t : context_.replay->feed().device_topics()) {
    if (t == topic) return true;
  }
  return false;
}

core::InitResult<std::unique_ptr<hal::SerialPort>> DeviceIo::tap(std::unique_ptr<hal::SerialPort> inner, std::string_view iface, IoBudget budget) {
  return wrap<io::TapSerialPort>(std::move(inner), iface, budget);
}
core::InitResult<std::unique_ptr<hal::BusDevice>> DeviceIo::tap(std::unique_ptr<hal::BusDevice> inner, std::uint8_t read_flag,
                                                               std::string_view iface, IoBudget budget) {
  return wrap<io::TapBusDevice>(std::move(inner), iface, budget, read_flag);
}
core::InitResult<std::unique_ptr<hal::GpioLine>> DeviceIo::tap(std::unique_ptr<hal::GpioLine> inner, std::string_view iface, IoBudget budget) {
  return wrap<io::TapGpioLine>(std::move(inner), iface, budget);
}
core::InitResult<std::unique_ptr<hal::HidDevice>> DeviceIo::tap(std::unique_ptr<hal::HidDevice> inner, std::string_view iface, IoBudget budget) {
  return wrap<io::TapHidDevice>(std::move(inner), iface, budget);
}
core::InitResult<std::unique_ptr<hal::UsbDevice>> DeviceIo::tap(std::unique_ptr<hal::UsbDevice> inner, std::string_view iface, IoBudget budget) {
  return wrap<io::TapUsbDevice>(std::move(inner), iface, budget);
}
core::InitResult<std::unique_ptr<hal::CanBus>> DeviceIo::tap(std::unique_ptr<hal::CanBus> inner, std::string_view iface, IoBudget budget) {
  return wrap<io::TapCanBus>(std::move(inner), iface, budget);
}
core::InitResult<std::unique_ptr<hal::VideoSource>> DeviceIo::tap(std::unique_ptr<hal::VideoSource> inner, std::string_view iface, IoBudget budget) {
  return wrap<io::TapVideoSource>(std::move(inner), iface, budget);
}

core::InitResult<std::unique_ptr<hal::SerialPort>> DeviceIo::replay_serial(std::string_view iface) {
  return replay<io::ReplaySerialPort, hal::SerialPort>(iface);
}
core::InitResult<std::unique_ptr<hal::BusDevice>> DeviceIo::replay_bus(std::string_view iface, std::uint8_t read_flag) {
  return replay<io::ReplayBusDevice, hal::BusDevice>(iface, read_flag);
}
core::InitResult<std::unique_ptr<hal::GpioLine>> DeviceIo::replay_gpio(std::string_view iface) {
  return replay<io::ReplayGpioLine, hal::GpioLine>(iface);
}
core::InitResult<std::unique_ptr<hal::HidDevice>> DeviceIo::replay_hid(std::string_view iface) {
  return replay<io::ReplayHidDevice, hal::HidDevice>(iface);
}
core::InitResult<std::unique_ptr<hal::UsbDevice>> DeviceIo::replay_usb(std::string_view iface) {
  return replay<io::ReplayUsbDevice, hal::UsbDevice>(iface);
}
core::InitResult<std::unique_ptr<hal::CanBus>> DeviceIo::replay_can(std::string_view iface) {
  return replay<io::ReplayCanBus, hal::CanBus>(iface);
}
core::InitResult<std::unique_ptr<hal::VideoSource>> DeviceIo::replay_video(std::string_view iface, const hal::VideoFormat& format) {
  return replay<io::ReplayVideoSource, hal::VideoSource>(iface, format);
}

}  // namespace strata::apps

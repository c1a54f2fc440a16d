#include "gnss_device.hpp"

#include <atomic>

#include "strata/apps/device_io.hpp"
#include "strata/apps/mount_config.hpp"
#include "strata/apps/navigation/navigation_task.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/apps/record_messages.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/drivers/gnss/gnss_driver.hpp"
#include "strata/hal/linux/serial.hpp"
#include "strata/hal/soft/soft_serial_port.hpp"
#include "strata/sim/ubx_gnss_emulator.hpp"

namespace strata::apps {

namespace {
namespace gnss = drivers::gnss;

constexpr int kDriverPriority = 15;
constexpr int kConsumerPriority = 10;
constexpr core::Duration kDriverCost = core::Duration::microseconds(30);
constexpr core::Duration kConsumerPeriod = core::Duration::milliseconds(100);
constexpr core::Duration kConsumerCost = core::Duration::microseconds(10);
constexpr std::size_t kRecordSlots = 32;  // 1.3 s at the receiver's top rate of 25 Hz

using FixConsumer = QueueDrainTask<gnss::GnssDriver::Queue, gnss::GnssFix>;

class GnssDevice final : public DeviceRuntime {
 public:
  GnssDevice(std::string name, std::unique_ptr<sim::UbxGnssEmulator> emulator, std::unique_ptr<hal::SerialPort> port,
             core::Duration period)
      : name_(std::move(name)),
        emulator_(std::move(emulator)),
        port_(std::move(port)),
        driver_(std::make_unique<gnss::GnssDriver>(name_ + ".driver", *port_)),
        consumer_(std::make_unique<FixConsumer>(name_ + ".consumer", driver_->fixes())),
        period_(period) {}

  std::string_view name() const override { return name_; }
  std::string_view kind() const override { return "gnss"; }

  core::InitStatus register_tasks(rtos_sim::Executive& executive) override {
    STRATA_CHECK(add_periodic_task(executive, *driver_, period_, kDriverPriority, kDriverCost));
    STRATA_CHECK(add_periodic_task(executive, *consumer_, kConsumerPeriod, kConsumerPriority, kConsumerCost));
    return core::Ok{};
  }

  DeviceHealth health() const override {
    const gnss::GnssStats s = driver_->stats();
    DeviceHealth h{s.fixes, s.queue_drops, s.errors(), s.connected};
    h.record_drops = stream_ ? stream_->drops() : 0;
    return h;
  }

  // Start-up: every fix also goes to /<name>/fix as sensor_msgs/msg/NavSatFix.
  core::InitStatus attach_recorder(Recorder& recorder) {
    const std::size_t slot_bytes = core::ros2::encoded_size(fix_message(name_, gnss::GnssFix{}));
    STRATA_TRY(stream, recorder.add_stream(name_ + ".fix", kRecordSlots, slot_bytes));
    STRATA_TRY(channel, recorder.add_channel<core::ros2::NavSatFix>("/" + name_ + "/fix"));
    stream_ = stream;
    channel_ = channel;
    consumer_->set_on_item(&GnssDevice::hand_over_fix, this);
    return core::Ok{};
  }
  // Start-up: every fix also goes to the navigation.
  void attach_navigation(NavigationTask& navigation) {
    navigation_ = &navigation;
    consumer_->set_on_item(&GnssDevice::hand_over_fix, this);
  }

  void shutdown() override {}  // the receiver needs no command to stop

 private:
  static void hand_over_fix(void* self, const gnss::GnssFix& fix) {
    auto& d = *static_cast<GnssDevice*>(self);
    if (d.stream_) d.stream_->record(d.channel_, fix.time, fix_message(d.name_, fix));
    if (d.navigation_) d.navigation_->push_fix(fix);
  }

  std::string name_;
  std::unique_ptr<sim::UbxGnssEmulator> emulator_;
  std::unique_ptr<hal::SerialPort> port_;
  std::unique_ptr<gnss::GnssDriver> driver_;
  std::unique_ptr<FixConsumer> consumer_;
  core::Duration period_;
  RecordStream* stream_ = nullptr;
  std::uint16_t channel_ = 0;
  NavigationTask* navigation_ = nullptr;
};

core::InitResult<std::unique_ptr<DeviceRuntime>> with_recording(std::unique_ptr<GnssDevice> device,
                                                                const DeviceContext& context) {
  if (context.recorder) STRATA_CHECK(device->attach_recorder(*context.recorder));
  return std::unique_ptr<DeviceRuntime>(std::move(device));
}

}  // namespace

core::InitResult<std::unique_ptr<DeviceRuntime>> make_gnss_device(const DeviceConfig& config,
                                                                  const DeviceContext& context) {
  const ConfigReader r(context.source, "devices." + config.name);
  const YAML::Node& s = config.settings;
  STRATA_CHECK(r.only_keys(s, {"port", "baud", "period_ms", "quality", "rate_hz", "latitude_deg", "longitude_deg",
                               "height_m", "mount"}));
  STRATA_TRY(baud, r.integer_or(s, "baud", 115200, 1200, 4000000));
  STRATA_TRY(period_ms, r.integer_or(s, "period_ms", 20, 1, 200));
  STRATA_TRY(port_path, r.string_or(s, "port", ""));
  const core::Duration period = core::Duration::milliseconds(period_ms);
  // NAV-PVT is 100 bytes a solution: a 20 ms recorder period holds a few reads at most.
  constexpr IoBudget kSerialIo{64, 1024};
  // The antenna on a mast above the body origin by default.
  sim::SensorMount mast;
  mast.p_body_sensor_m = Eigen::Vector3d(0.0, 0.0, 0.2);
  STRATA_TRY(mount, read_mount(r, s, mast));
  DeviceIo io(config, context);
  const auto make = [&](std::unique_ptr<sim::UbxGnssEmulator> emulator,
                        std::unique_ptr<hal::SerialPort> port) -> core::InitResult<std::unique_ptr<DeviceRuntime>> {
    STRATA_TRY(tapped, io.tap(std::move(port), "serial", kSerialIo));
    auto device = std::make_unique<GnssDevice>(config.name, std::move(emulator), std::move(tapped), period);
    if (context.navigation != nullptr && context.navigation_config.gnss == config.name) {
      context.navigation->set_antenna(mount.p_body_sensor_m, static_cast<std::uint32_t>(baud));
      device->attach_navigation(*context.navigation);
    }
    return with_recording(std::move(device), context);
  };
  if (io.replaying()) {
    STRATA_TRY(port, io.replay_serial("serial"));
    return make(nullptr, std::move(port));
  }
  if (context.backend == Backend::sim) {
    sim::GnssEmulatorConfig emulator_config;
    emulator_config.baud = static_cast<std::uint32_t>(baud);
    emulator_config.seed = context.seed;
    STRATA_TRY(quality, r.string_or(s, "quality", "standard"));
    if (quality == "rtk") {
      emulator_config.quality = sim::GnssQuality::rtk_fixed;
    } else if (quality != "standard") {
      return r.error(s["quality"], "quality", "must be 'standard' or 'rtk', got '" + quality + "'");
    }
    STRATA_TRY(rate_hz, r.number_or(s, "rate_hz", 5.0, 0.1, 25.0));
    STRATA_TRY(latitude, r.number_or(s, "latitude_deg", emulator_config.latitude_deg, -89.0, 89.0));
    STRATA_TRY(longitude, r.number_or(s, "longitude_deg", emulator_config.longitude_deg, -180.0, 180.0));
    STRATA_TRY(height, r.number_or(s, "height_m", emulator_config.height_ellipsoid_m, -500.0, 9000.0));
    emulator_config.rate_hz = rate_hz;
    emulator_config.latitude_deg = latitude;
    emulator_config.longitude_deg = longitude;
    emulator_config.height_ellipsoid_m = height;
    if (context.scenario) {
      // Latitude, longitude and height are then the world frame's origin.
      emulator_config.scene = sim::GnssScene{&context.scenario->trajectory(), mount};
    }
    auto emulator = std::make_unique<sim::UbxGnssEmulator>(emulator_config);
    auto port = std::make_unique<hal::soft::SoftSerialPort>(port_path.empty() ? "sim:" + config.name : port_path,
                                                            *context.clock, *emulator, static_cast<std::uint32_t>(baud));
    return make(std::move(emulator), std::move(port));
  }
  if (port_path.empty()) return r.error(s, "port", "missing (the receiver's tty, e.g. /dev/ttyTHS1)");
  auto opened = hal::linux_backend::open_serial(hal::SerialConfig{port_path, static_cast<std::uint32_t>(baud)});
  if (!opened.ok()) return core::InitError{opened.error().code, "gnss " + config.name + ": " + opened.error().message};
  return make(nullptr, std::move(opened).value());
}

}  // namespace strata::apps

#include "rplidar_device.hpp"

#include <array>
#include <atomic>
#include <optional>

#include "strata/apps/device_io.hpp"
#include "strata/apps/mapping/mapping_task.hpp"
#include "strata/apps/mount_config.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/apps/record_messages.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/drivers/rplidar/driver.hpp"
#include "strata/hal/linux/serial.hpp"
#include "strata/hal/soft/soft_serial_port.hpp"
#include "strata/sim/rplidar_emulator.hpp"

namespace strata::apps {

namespace {
namespace rp = drivers::rplidar;

constexpr int kDriverPriority = 20;
constexpr int kConsumerPriority = 10;
constexpr core::Duration kDriverCost = core::Duration::microseconds(60);
constexpr core::Duration kConsumerPeriod = core::Duration::milliseconds(50);
constexpr core::Duration kConsumerCost = core::Duration::microseconds(20);
constexpr std::size_t kRecordSlots = 8;  // revolutions: 0.5 s at the A2's top 15 Hz
// The serial traffic: at 256000 baud a 20 ms recorder period brings about 512 bytes, read every 5 ms.
constexpr IoBudget kSerialIo{128, 1024};
constexpr double kMaxRange_m = 12.0;  // the A2's rated range (both models)

using RevolutionConsumer = QueueDrainTask<rp::RplidarDriver::RevolutionQueue, rp::Revolution>;

bool reports_dense_mode(sim::RplidarModel model) {
  for (const sim::RplidarModeSpec& m : sim::rplidar_scan_modes(model)) {
    if (m.answer_type == rp::answer_type::dense_capsuled) return true;
  }
  return false;
}

class RplidarDevice final : public DeviceRuntime {
 public:
  RplidarDevice(std::string name, std::unique_ptr<sim::RplidarEmulator> emulator, std::unique_ptr<hal::SerialPort> port,
                const core::Clock& clock, const rp::DriverConfig& driver_config, core::Duration period)
      : name_(std::move(name)),
        task_name_(name_ + ".driver"),
        emulator_(std::move(emulator)),
        port_(std::move(port)),
        driver_(std::make_unique<rp::RplidarDriver>(*port_, clock, with_task_name(driver_config))),
        consumer_(std::make_unique<RevolutionConsumer>(name_ + ".consumer", driver_->revolutions())),
        period_(period) {}

  std::string_view name() const override { return name_; }
  std::string_view kind() const override { return "rplidar"; }

  core::InitStatus register_tasks(rtos_sim::Executive& executive) override {
    STRATA_CHECK(add_periodic_task(executive, *driver_, period_, kDriverPriority, kDriverCost));
    STRATA_CHECK(add_periodic_task(executive, *consumer_, kConsumerPeriod, kConsumerPriority, kConsumerCost));
    return core::Ok{};
  }

  DeviceHealth health() const override {
    const rp::DriverCounters c = driver_->counters();
    DeviceHealth h;
    h.samples = c.samples;
    h.drops = c.revolution_drops;
    h.errors = c.protocol_errors + c.timeouts + c.io_errors + c.unsupported_modes;
    h.connected = c.state == rp::DriverState::scanning;
    h.record_drops = stream_ ? stream_->drops() : 0;
    return h;
  }

  // Start-up: every revolution also goes to /<name>/scan as sensor_msgs/msg/LaserScan.
  core::InitStatus attach_recorder(Recorder& recorder) {
    rp::Revolution full;
    full.count = rp::kMaxPointsPerRevolution;
    const std::size_t slot_bytes = core::ros2::encoded_size(scan_message(name_, full, ranges_m_, intensities_));
    STRATA_TRY(stream, recorder.add_stream(name_ + ".scan", kRecordSlots, slot_bytes));
    STRATA_TRY(channel, recorder.add_channel<core::ros2::LaserScan>("/" + name_ + "/scan"));
    stream_ = stream;
    channel_ = channel;
    consumer_->set_on_item(&RplidarDevice::on_revolution, this);
    return core::Ok{};
  }
  // Start-up: every revolution also goes to the mapper.
  void attach_mapping(MappingTask& mapping, const sim::SensorMount& mount) {
    mapping.set_lidar(sim::T_body_sensor(mount), kMaxRange_m);
    mapping_ = &mapping;
    consumer_->set_on_item(&RplidarDevice::on_revolution, this);
  }

  void shutdown() override { driver_->shutdown(); }

 private:
  static void on_revolution(void* self, const rp::Revolution& rev) {
    auto& d = *static_cast<RplidarDevice*>(self);
    if (rev.count == 0) return;
    if (d.mapping_) d.mapping_->push_scan(rev);
    if (d.stream_) d.stream_->record(d.channel_, rev.points[0].time, scan_message(d.name_, rev, d.ranges_m_, d.intensities_));
  }
  rp::DriverConfig with_task_name(rp::DriverConfig c) const {
    c.task_name = task_name_;
    return c;
  }

  std::string name_;
  std::string task_name_;
  // Declaration order is destruction order in reverse: the driver goes before the port and the device.
  std::unique_ptr<sim::RplidarEmulator> emulator_;
  std::unique_ptr<hal::SerialPort> port_;
  std::unique_ptr<rp::RplidarDriver> driver_;
  std::unique_ptr<RevolutionConsumer> consumer_;
  core::Duration period_;
  RecordStream* stream_ = nullptr;
  std::uint16_t channel_ = 0;
  MappingTask* mapping_ = nullptr;
  std::array<float, rp::kMaxPointsPerRevolution> ranges_m_{};  // the consumer's encoding scratch
  std::array<float, rp::kMaxPointsPerRevolution> intensities_{};
};

core::InitResult<std::unique_ptr<DeviceRuntime>> with_consumers(std::unique_ptr<RplidarDevice> device,
                                                                const DeviceContext& context, const sim::SensorMount& mount) {
  if (context.recorder) STRATA_CHECK(device->attach_recorder(*context.recorder));
  if (context.mapping && context.mapping_config.lidar == device->name()) device->attach_mapping(*context.mapping, mount);
  return std::unique_ptr<DeviceRuntime>(std::move(device));
}
}  // namespace

core::InitResult<std::unique_ptr<DeviceRuntime>> make_rplidar_device(const DeviceConfig& config,
                                                                     const DeviceContext& context) {
  const ConfigReader r(context.source, "devices." + config.name);
  const YAML::Node& s = config.settings;
  STRATA_CHECK(r.only_keys(s, {"port", "baud", "model", "mode", "period_ms", "mount"}));
  STRATA_TRY(model_name, r.string_or(s, "model", "a2m8"));
  sim::RplidarModel model = sim::RplidarModel::a2m8;
  if (model_name == "a2m12") {
    model = sim::RplidarModel::a2m12;
  } else if (model_name != "a2m8") {
    return r.error(s["model"], "model", "must be 'a2m8' or 'a2m12', got '" + model_name + "'");
  }
  // The model's native rate unless told otherwise (A2M8 115200, A2M12 256000).
  STRATA_TRY(baud, r.integer_or(s, "baud", model == sim::RplidarModel::a2m12 ? 256000 : 115200, 1200, 4000000));
  STRATA_TRY(mode_name, r.string_or(s, "mode", "standard"));
  rp::DriverConfig driver_config;
  const std::optional<rp::ScanMode> mode = rp::scan_mode_named(mode_name);
  if (!mode) {
    return r.error(s["mode"], "mode",
                   "must be 'standard', 'express', 'dense', 'sensitivity' or 'typical', got '" + mode_name + "'");
  }
  driver_config.mode = *mode;
  driver_config.baud = static_cast<std::uint32_t>(baud);
  STRATA_TRY(period_ms, r.integer_or(s, "period_ms", 5, 1, 50));
  STRATA_TRY(port_path, r.string_or(s, "port", ""));
  const core::Duration period = core::Duration::milliseconds(period_ms);
  // On top of the vehicle by default, scanning level.
  sim::SensorMount on_top;
  on_top.p_body_sensor_m = Eigen::Vector3d(0.0, 0.0, 0.12);
  STRATA_TRY(mount, read_mount(r, s, on_top));

  DeviceIo io(config, context);
  const auto make = [&](std::unique_ptr<sim::RplidarEmulator> emulator,
                        std::unique_ptr<hal::SerialPort> port) -> core::InitResult<std::unique_ptr<DeviceRuntime>> {
    STRATA_TRY(tapped, io.tap(std::move(port), "serial", kSerialIo));
    return with_consumers(std::make_unique<RplidarDevice>(config.name, std::move(emulator), std::move(tapped),
                                                          *context.clock, driver_config, period),
                          context, mount);
  };
  if (io.replaying()) {
    STRATA_TRY(port, io.replay_serial("serial"));
    return make(nullptr, std::move(port));
  }
  if (context.backend == Backend::sim) {
    if (*mode == rp::ScanMode::dense && !reports_dense_mode(model)) {
      return r.error(s["mode"], "mode", "the emulated " + model_name + " reports no dense mode (the a2m12 has DenseBoost)");
    }
    sim::RplidarEmulatorConfig emulator_config;
    emulator_config.model = model;
    emulator_config.seed = context.seed;
    if (context.scenario) {
      sim::RplidarScene scene;
      scene.scene = context.scenario->scene();
      scene.mount = mount;
      emulator_config.scene = scene;
    }
    auto emulator = std::make_unique<sim::RplidarEmulator>(emulator_config);
    auto port = std::make_unique<hal::soft::SoftSerialPort>(port_path.empty() ? "sim:" + config.name : port_path,
                                                            *context.clock, *emulator,
                                                            static_cast<std::uint32_t>(baud));
    return make(std::move(emulator), std::move(port));
  }
  if (port_path.empty()) return r.error(s, "port", "missing (the tty of the lidar, e.g. /dev/ttyUSB0)");
  auto opened = hal::linux_backend::open_serial(hal::SerialConfig{port_path, static_cast<std::uint32_t>(baud)});
  if (!opened.ok()) {
    return core::InitError{opened.error().code, "rplidar " + config.name + ": " + opened.error().message};
  }
  return make(nullptr, std::move(opened).value());
}

}  // namespace strata::apps

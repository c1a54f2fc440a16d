#include "strata/apps/devices/bmi055_device.hpp"

#include <atomic>
#include <numbers>

#include "strata/apps/device_io.hpp"
#include "strata/apps/mount_config.hpp"
#include "strata/apps/navigation/navigation_task.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/apps/record_messages.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/core/random.hpp"
#include "strata/drivers/bmi055/driver.hpp"
#include "strata/hal/linux/gpio.hpp"
#include "strata/hal/linux/i2c.hpp"
#include "strata/hal/linux/spi.hpp"
#include "strata/hal/soft/soft_bus_device.hpp"
#include "strata/hal/soft/soft_gpio_line.hpp"
#include "strata/sim/bmi055_emulator.hpp"

namespace strata::apps {

namespace {
namespace bmi = drivers::bmi055;

constexpr int kDriverPriority = 30;  // above the lidar: the accel FIFO holds only 16 ms
constexpr int kConsumerPriority = 10;
constexpr core::Duration kDriverCost = core::Duration::microseconds(30);
constexpr core::Duration kConsumerPeriod = core::Duration::milliseconds(10);  // the queue holds 128 ms
constexpr core::Duration kConsumerCost = core::Duration::microseconds(10);
constexpr std::size_t kRecordSlots = 1024;  // 256 ms of both dies at 2 kHz

// Where the consumer records each sample, when recording is on.
struct ImuRecordTap {
  RecordStream* stream = nullptr;
  std::uint16_t channel = 0;
  std::string_view frame_id;
};

// Drains the sample queue and counts, until the estimator takes over that role.
class SampleConsumer final : public core::Task {
 public:
  SampleConsumer(std::string name, bmi::Bmi055Driver::SampleQueue& queue) : name_(std::move(name)), queue_(queue) {}
  std::string_view name() const override { return name_; }
  void step(core::Timestamp /*now*/) override {
    bmi::ImuSample s;
    while (queue_.try_pop(s)) {
      if (tap_.stream) {
        const ImuField field = s.sensor == bmi::ImuSensor::accel ? ImuField::linear_acceleration : ImuField::angular_velocity;
        tap_.stream->record(tap_.channel, s.time, imu_message(tap_.frame_id, s.time, field, s.value.x, s.value.y, s.value.z));
      }
      if (navigation_) {
        navigation_->push_inertial({s.time, s.sensor == bmi::ImuSensor::gyro, {s.value.x, s.value.y, s.value.z}});
      }
      auto& counter = s.sensor == bmi::ImuSensor::accel ? accel_ : gyro_;
      counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    }
  }
  std::uint64_t accel() const { return accel_.load(std::memory_order_relaxed); }
  std::uint64_t gyro() const { return gyro_.load(std::memory_order_relaxed); }
  void set_record_tap(const ImuRecordTap& tap) { tap_ = tap; }  // start-up only
  void set_navigation(NavigationTask* navigation) { navigation_ = navigation; }  // start-up only
  const RecordStream* record_stream() const { return tap_.stream; }

 private:
  std::string name_;
  bmi::Bmi055Driver::SampleQueue& queue_;
  std::atomic<std::uint64_t> accel_{0};
  std::atomic<std::uint64_t> gyro_{0};
  ImuRecordTap tap_;
  NavigationTask* navigation_ = nullptr;
};

struct Hardware {
  std::unique_ptr<sim::Bmi055Emulator> emulator;  // sim only
  std::unique_ptr<hal::BusDevice> accel;
  std::unique_ptr<hal::BusDevice> gyro;
  std::unique_ptr<hal::GpioLine> drdy;       // accelerometer INT1; may be null: polling
  std::unique_ptr<hal::GpioLine> gyro_drdy;  // gyroscope INT3; may be null: read with the accelerometer
};

class Bmi055Device final : public DeviceRuntime {
 public:
  Bmi055Device(std::string name, Hardware hw, const core::Clock& clock, core::Duration period)
      : name_(std::move(name)),
        hw_(std::move(hw)),
        driver_(std::make_unique<bmi::Bmi055Driver>(name_, *hw_.accel, *hw_.gyro, hw_.drdy.get(), clock,
                                                    bmi::Bmi055Config{}, hw_.gyro_drdy.get())),
        consumer_(std::make_unique<SampleConsumer>(name_ + ".consumer", driver_->samples())),
        period_(period) {}

  std::string_view name() const override { return name_; }
  std::string_view kind() const override { return "bmi055"; }

  core::InitStatus register_tasks(rtos_sim::Executive& executive) override {
    STRATA_CHECK(add_periodic_task(executive, *driver_, period_, kDriverPriority, kDriverCost));
    STRATA_CHECK(add_periodic_task(executive, *consumer_, kConsumerPeriod, kConsumerPriority, kConsumerCost));
    return core::Ok{};
  }

  DeviceHealth health() const override {
    const bmi::Bmi055Stats s = driver_->stats();
    DeviceHealth h;
    h.samples = s.accel_samples + s.gyro_samples;
    h.drops = s.queue_drops;
    h.errors = s.error_count - s.queue_drops;  // drops are reported on their own
    h.connected = s.state == bmi::Bmi055State::read_fifo;
    h.record_drops = consumer_->record_stream() ? consumer_->record_stream()->drops() : 0;
    return h;
  }

  // Start-up: every sample of either die also goes to /<name>/imu as sensor_msgs/msg/Imu.
  core::InitStatus attach_recorder(Recorder& recorder) {
    const std::size_t slot_bytes =
        core::ros2::encoded_size(imu_message(name_, core::Timestamp{}, ImuField::angular_velocity, 0, 0, 0));
    STRATA_TRY(stream, recorder.add_stream(name_ + ".imu", kRecordSlots, slot_bytes));
    STRATA_TRY(channel, recorder.add_channel<core::ros2::Imu>("/" + name_ + "/imu"));
    consumer_->set_record_tap(ImuRecordTap{stream, channel, name_});
    return core::Ok{};
  }

  void shutdown() override { driver_->shutdown(); }
  // Start-up: every sample also goes to the navigation.
  void attach_navigation(NavigationTask& navigation) { consumer_->set_navigation(&navigation); }

  const bmi::Bmi055Driver& driver() const { return *driver_; }
  const SampleConsumer& consumer() const { return *consumer_; }

 private:
  std::string name_;
  // Destroyed in reverse: the consumer and driver before the buses and the emulator they use.
  Hardware hw_;
  std::unique_ptr<bmi::Bmi055Driver> driver_;
  std::unique_ptr<SampleConsumer> consumer_;
  core::Duration period_;
};

core::InitResult<std::unique_ptr<DeviceRuntime>> with_recording(std::unique_ptr<Bmi055Device> device,
                                                                const DeviceContext& context) {
  if (context.recorder) STRATA_CHECK(device->attach_recorder(*context.recorder));
  return std::unique_ptr<DeviceRuntime>(std::move(device));
}

// Register traffic: at 1 kHz polling each die costs a status read and a FIFO burst (up to 600 bytes on
// the gyroscope) per period, 20 of each per 20 ms recorder period; edges are fewer.
constexpr IoBudget kBusIo{256, 1024};
constexpr IoBudget kEdgeIo{128, 128};

// With device traffic recorded: every interface behind its tap.
core::InitStatus tap_hardware(DeviceIo& io, Hardware& hw, std::uint8_t read_flag) {
  STRATA_TRY(accel, io.tap(std::move(hw.accel), read_flag, "accel", kBusIo));
  STRATA_TRY(gyro, io.tap(std::move(hw.gyro), read_flag, "gyro", kBusIo));
  STRATA_TRY(drdy, io.tap(std::move(hw.drdy), "int1", kEdgeIo));
  STRATA_TRY(gyro_drdy, io.tap(std::move(hw.gyro_drdy), "int3", kEdgeIo));
  hw.accel = std::move(accel);
  hw.gyro = std::move(gyro);
  hw.drdy = std::move(drdy);
  hw.gyro_drdy = std::move(gyro_drdy);
  return core::Ok{};
}

core::InitError named(const DeviceConfig& config, const core::InitError& e) {
  return core::InitError{e.code, "bmi055 " + config.name + ": " + e.message};
}

// Both dies' interrupt pins are configured push-pull, active high: a rising edge is a FIFO watermark.
core::InitResult<std::unique_ptr<hal::GpioLine>> open_drdy_line(const DeviceConfig& config, const std::string& chip,
                                                               std::int64_t line) {
  hal::GpioConfig gpio;
  gpio.chip_path = chip;
  gpio.line_offset = static_cast<unsigned>(line);
  gpio.edges = hal::GpioEdgeKind::rising;
  gpio.consumer = "strata-" + config.name;
  auto opened = hal::linux_backend::open_gpio_line(gpio);
  if (!opened.ok()) return named(config, opened.error());
  return std::move(opened).value();
}

}  // namespace

core::InitResult<std::unique_ptr<DeviceRuntime>> make_bmi055_device(const DeviceConfig& config,
                                                                    const DeviceContext& context) {
  const ConfigReader r(context.source, "devices." + config.name);
  const YAML::Node& s = config.settings;
  STRATA_CHECK(r.only_keys(s, {"bus", "accel_path", "gyro_path", "accel_address", "gyro_address", "spi_speed_hz",
                               "drdy_chip", "drdy_line", "gyro_drdy_chip", "gyro_drdy_line", "period_ms", "mount"}));
  STRATA_TRY(bus, r.string_or(s, "bus", "spi"));
  if (bus != "spi" && bus != "i2c") return r.error(s["bus"], "bus", "must be 'spi' or 'i2c', got '" + bus + "'");
  const bool spi = bus == "spi";
  STRATA_TRY(accel_path, r.string_or(s, "accel_path", ""));
  STRATA_TRY(gyro_path, r.string_or(s, "gyro_path", ""));
  STRATA_TRY(accel_address, r.integer_or(s, "accel_address", 0x18, 0x08, 0x77));
  STRATA_TRY(gyro_address, r.integer_or(s, "gyro_address", 0x68, 0x08, 0x77));
  STRATA_TRY(spi_speed_hz, r.integer_or(s, "spi_speed_hz", 10'000'000, 100'000, 10'000'000));
  STRATA_TRY(drdy_chip, r.string_or(s, "drdy_chip", ""));
  STRATA_TRY(drdy_line, r.integer_or(s, "drdy_line", 0, 0, 1023));
  STRATA_TRY(gyro_drdy_chip, r.string_or(s, "gyro_drdy_chip", ""));
  STRATA_TRY(gyro_drdy_line, r.integer_or(s, "gyro_drdy_line", 0, 0, 1023));
  STRATA_TRY(period_ms, r.integer_or(s, "period_ms", 1, 1, 4));
  const core::Duration period = core::Duration::milliseconds(period_ms);
  const auto accel_addr = static_cast<std::uint8_t>(accel_address);
  const auto gyro_addr = static_cast<std::uint8_t>(gyro_address);

  // At the body origin, aligned with it, by default.
  STRATA_TRY(mount, read_mount(r, s, sim::SensorMount{}));
  Hardware hw;
  DeviceIo io(config, context);
  const std::uint8_t read_flag = spi ? 0x80 : 0x00;
  const auto make = [&](Hardware parts) -> core::InitResult<std::unique_ptr<DeviceRuntime>> {
    STRATA_CHECK(tap_hardware(io, parts, read_flag));
    auto device = std::make_unique<Bmi055Device>(config.name, std::move(parts), *context.clock, period);
    if (context.navigation != nullptr && context.navigation_config.imu == config.name) {
      context.navigation->set_imu_mount(mount.q_body_sensor);
      device->attach_navigation(*context.navigation);
    }
    return with_recording(std::move(device), context);
  };
  if (io.replaying()) {
    // The lines the recording had: the log has their channels only if they were configured.
    STRATA_TRY(accel, io.replay_bus("accel", read_flag));
    STRATA_TRY(gyro, io.replay_bus("gyro", read_flag));
    hw.accel = std::move(accel);
    hw.gyro = std::move(gyro);
    if (io.logged("int1")) {
      STRATA_TRY(drdy, io.replay_gpio("int1"));
      hw.drdy = std::move(drdy);
    }
    if (io.logged("int3")) {
      STRATA_TRY(gyro_drdy, io.replay_gpio("int3"));
      hw.gyro_drdy = std::move(gyro_drdy);
    }
    return make(std::move(hw));
  }
  if (context.backend == Backend::sim) {
    sim::Bmi055EmulatorConfig emulator_config;
    emulator_config.seed = context.seed;
    emulator_config.power_on = context.clock->now();
    if (context.scenario) {
      // A real part's turn-on zero-rate offset, seeded within the datasheet's +-1 deg/s per axis: what
      // the navigation's rest calibration is there for.
      core::Rng rng(context.seed ^ 0x6B1A5ULL);
      constexpr double kMaxGyroOffset_rad_s = 1.0 * std::numbers::pi / 180.0;
      for (int axis = 0; axis < 3; ++axis) {
        emulator_config.errors.gyro_bias_radps[static_cast<std::size_t>(axis)] = rng.uniform(-kMaxGyroOffset_rad_s, kMaxGyroOffset_rad_s);
      }
      sim::Bmi055Motion& motion = emulator_config.motion;
      motion.trajectory = &context.scenario->trajectory();
      motion.q_body_sensor = mount.q_body_sensor;
      motion.p_body_sensor_m = mount.p_body_sensor_m;
      motion.time_offset_s = mount.time_offset_s;
    }
    hw.emulator = std::make_unique<sim::Bmi055Emulator>(emulator_config);
    const core::Clock& clock = *context.clock;
    const std::string accel_name = accel_path.empty() ? "sim:" + config.name + ".accel" : accel_path;
    const std::string gyro_name = gyro_path.empty() ? "sim:" + config.name + ".gyro" : gyro_path;
    if (spi) {
      hw.accel = std::make_unique<hal::soft::SoftSpiDevice>(accel_name, clock, hw.emulator->accel_bus());
      hw.gyro = std::make_unique<hal::soft::SoftSpiDevice>(gyro_name, clock, hw.emulator->gyro_bus());
    } else {
      hw.accel = std::make_unique<hal::soft::SoftI2cDevice>(accel_name, accel_addr, clock, hw.emulator->accel_bus());
      hw.gyro = std::make_unique<hal::soft::SoftI2cDevice>(gyro_name, gyro_addr, clock, hw.emulator->gyro_bus());
    }
    hw.drdy = std::make_unique<hal::soft::SoftGpioLine>(
        drdy_chip.empty() ? "sim:" + config.name + ".int1" : drdy_chip, clock, hw.emulator->accel_int1(),
        hal::GpioEdgeKind::rising);
    hw.gyro_drdy = std::make_unique<hal::soft::SoftGpioLine>(
        gyro_drdy_chip.empty() ? "sim:" + config.name + ".int3" : gyro_drdy_chip, clock, hw.emulator->gyro_int3(),
        hal::GpioEdgeKind::rising);
    return make(std::move(hw));
  }

  if (accel_path.empty())
    return r.error(s, "accel_path", spi ? "missing (the spidev node of the accelerometer, e.g. /dev/spidev0.0)"
                                        : "missing (the i2c-dev node, e.g. /dev/i2c-1)");
  if (spi && gyro_path.empty())
    return r.error(s, "gyro_path", "missing (the spidev node of the gyroscope, e.g. /dev/spidev0.1)");
  if (spi) {
    // SPI mode 3, as PX4 and ArduPilot run the part.
    auto a = hal::linux_backend::open_spi(hal::SpiConfig{accel_path, static_cast<std::uint32_t>(spi_speed_hz), 3});
    if (!a.ok()) return named(config, a.error());
    auto g = hal::linux_backend::open_spi(hal::SpiConfig{gyro_path, static_cast<std::uint32_t>(spi_speed_hz), 3});
    if (!g.ok()) return named(config, g.error());
    hw.accel = std::move(a).value();
    hw.gyro = std::move(g).value();
  } else {
    const std::string& gyro_bus = gyro_path.empty() ? accel_path : gyro_path;
    auto a = hal::linux_backend::open_i2c(hal::I2cConfig{accel_path, accel_addr});
    if (!a.ok()) return named(config, a.error());
    auto g = hal::linux_backend::open_i2c(hal::I2cConfig{gyro_bus, gyro_addr});
    if (!g.ok()) return named(config, g.error());
    hw.accel = std::move(a).value();
    hw.gyro = std::move(g).value();
  }
  if (!drdy_chip.empty()) {
    auto line = open_drdy_line(config, drdy_chip, drdy_line);
    if (!line.ok()) return line.error();
    hw.drdy = std::move(line).value();
  }
  if (!gyro_drdy_chip.empty()) {
    auto line = open_drdy_line(config, gyro_drdy_chip, gyro_drdy_line);
    if (!line.ok()) return line.error();
    hw.gyro_drdy = std::move(line).value();
  }
  return make(std::move(hw));
}

}  // namespace strata::apps

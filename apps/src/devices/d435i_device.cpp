#include "d435i_device.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "strata/apps/device_io.hpp"
#include "strata/apps/mapping/mapping_task.hpp"
#include "strata/apps/mount_config.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/apps/record_messages.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/core/buffer_pool.hpp"
#include "strata/drivers/d435i/depth_stream.hpp"
#include "strata/drivers/d435i/device_calibration.hpp"
#include "strata/drivers/d435i/imu_driver.hpp"
#include "strata/drivers/d435i/uvc_control.hpp"
#include "strata/hal/linux/hid.hpp"
#include "strata/hal/linux/usb.hpp"
#include "strata/hal/soft/soft_hid_device.hpp"
#include "strata/hal/soft/soft_usb_device.hpp"
#include "strata/sim/d435i_emulator.hpp"

namespace strata::apps {

namespace {
namespace d4 = drivers::d435i;

constexpr std::uint16_t kIntelVendorId = 0x8086;
constexpr std::uint16_t kD435iProductId = 0x0B3A;
constexpr int kImuPriority = 28;
constexpr int kDepthPriority = 22;
constexpr int kConsumerPriority = 10;
constexpr core::Duration kImuPeriod = core::Duration::milliseconds(5);
constexpr core::Duration kImuCost = core::Duration::microseconds(30);
constexpr core::Duration kDepthPeriod = core::Duration::milliseconds(5);
constexpr core::Duration kDepthCost = core::Duration::microseconds(150);  // one frame copy when one is due
constexpr core::Duration kConsumerPeriod = core::Duration::milliseconds(20);
constexpr core::Duration kConsumerCost = core::Duration::microseconds(10);
constexpr std::size_t kDepthBuffers = 6;  // assembling + queue + one being consumed
constexpr std::size_t kRecordImuSlots = 256;    // 390 ms at 650 samples/s
constexpr std::size_t kRecordImageSlots = 4;    // 44 ms at 90 fps: the recorder runs every 20 ms
constexpr std::size_t kRecordInfoSlots = 8;

using ImuConsumer = QueueDrainTask<d4::D435iImuDriver::Queue, d4::ImuSample>;

// Where the depth consumer records each frame (16UC1 image and its camera info), when recording is on.
struct DepthRecordTap {
  RecordStream* images = nullptr;
  RecordStream* infos = nullptr;
  std::uint16_t image_channel = 0;
  std::uint16_t info_channel = 0;
  std::string_view frame_id;
  const d4::DepthCalibration* calibration = nullptr;
};

// Takes depth frames until the mapper takes over that role, releasing each buffer to the pool.
class DepthConsumer final : public core::Task {
 public:
  DepthConsumer(std::string name, d4::DepthFrameAssembler::Queue& queue, core::BufferPool& pool)
      : name_(std::move(name)), queue_(queue), pool_(pool) {}
  std::string_view name() const override { return name_; }
  void step(core::Timestamp) override {
    d4::DepthFrame f;
    while (queue_.try_pop(f)) {
      if (mapping_) hand_to_mapper(f);
      if (tap_.images) record(f);
      (void)pool_.release(f.buffer);
    }
  }
  // Start-up only: every frame also goes to the mapper, with the intrinsics the device reported.
  void set_mapping(MappingTask& mapping, const d4::DepthCalibration& calibration) {
    mapping_ = &mapping;
    calibration_ = &calibration;
  }
  // Start-up only: also sizes the millimetre image for devices whose depth unit is not 1 mm.
  void set_record_tap(const DepthRecordTap& tap, std::size_t max_pixels) {
    tap_ = tap;
    millimetres_.assign(max_pixels, 0);
  }
  const DepthRecordTap& record_tap() const { return tap_; }

 private:
  void record(const d4::DepthFrame& f) {
    const std::span<const std::byte> pixels = pool_.data(f.buffer);
    core::ros2::Image image;
    image.header = core::ros2::Header{core::ros2::to_ros_time(f.capture), tap_.frame_id};
    image.width = f.width;
    image.height = f.height;
    image.encoding = "16UC1";
    image.step = std::uint32_t{f.width} * 2;
    image.data = {reinterpret_cast<const std::uint8_t*>(pixels.data()),
                  std::min(pixels.size(), std::size_t{image.step} * f.height)};
    if (f.depth_units_m != 0.001) image.data = in_millimetres(image.data, f.depth_units_m);
    tap_.images->record(tap_.image_channel, f.capture, image);
    const d4::DepthIntrinsics& in = tap_.calibration->intrinsics;
    tap_.infos->record(tap_.info_channel, f.capture,
                       camera_info_message(tap_.frame_id, f.capture, f.width, f.height, in.fx, in.fy, in.ppx, in.ppy));
  }

  void hand_to_mapper(const d4::DepthFrame& f) {
    const d4::DepthIntrinsics& in = calibration_->intrinsics;
    const std::span<const std::byte> pixels = pool_.data(f.buffer);
    mapping_->push_depth(DepthFrameView{f.capture, f.width, f.height, f.depth_units_m, in.fx, in.fy, in.ppx, in.ppy, pixels});
  }

  // ROS's 16UC1 depth is millimetres (REP 118): a device set to another unit has its counts scaled
  // (rounded, saturating; the device channel keeps the counts as they came).
  std::span<const std::uint8_t> in_millimetres(std::span<const std::uint8_t> z16, double units_m) {
    const std::size_t n = std::min(z16.size() / 2, millimetres_.size());
    const double scale = units_m * 1000.0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto counts = static_cast<double>(z16[2 * i] | (z16[2 * i + 1] << 8));
      millimetres_[i] = static_cast<std::uint16_t>(std::min(65535.0, std::round(counts * scale)));
    }
    return {reinterpret_cast<const std::uint8_t*>(millimetres_.data()), n * 2};
  }

  std::string name_;
  d4::DepthFrameAssembler::Queue& queue_;
  core::BufferPool& pool_;
  DepthRecordTap tap_;
  std::vector<std::uint16_t> millimetres_;
  MappingTask* mapping_ = nullptr;
  const d4::DepthCalibration* calibration_ = nullptr;
};

struct ImuRecordTap {
  RecordStream* stream = nullptr;
  std::uint16_t channel = 0;
  std::string_view frame_id;
};

void record_imu(void* context, const d4::ImuSample& s) {
  const auto& tap = *static_cast<const ImuRecordTap*>(context);
  const ImuField field = s.sensor == d4::ImuSensor::accel ? ImuField::linear_acceleration : ImuField::angular_velocity;
  tap.stream->record(tap.channel, s.host, imu_message(tap.frame_id, s.host, field, s.value.x, s.value.y, s.value.z));
}

struct Parts {
  std::unique_ptr<sim::D435iEmulator> emulator;  // sim only
  std::unique_ptr<hal::HidDevice> hid;
  std::unique_ptr<hal::UsbDevice> usb;
  // The 20 ms librealsense leaves between a HW-monitor command and its answer; the emulator answers at
  // once, so in simulation there is none (start-up only).
  d4::WaitFn hwm_wait = nullptr;
};

void sleep_ms(void*, std::uint32_t ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

class D435iDevice final : public DeviceRuntime {
 public:
  D435iDevice(std::string name, Parts parts, std::unique_ptr<core::BufferPool> pool, const core::Clock& clock,
              const d4::D435iImuConfig& imu_config, const d4::DepthStreamConfig& depth_config)
      : name_(std::move(name)),
        parts_(std::move(parts)),
        pool_(std::move(pool)),
        depth_config_(depth_config),
        imu_(std::make_unique<d4::D435iImuDriver>(name_ + ".imu", *parts_.hid, clock, imu_config)),
        depth_(std::make_unique<d4::D435iDepthDriver>(name_ + ".depth", *parts_.usb, *pool_, depth_config)),
        imu_consumer_(std::make_unique<ImuConsumer>(name_ + ".imu_consumer", imu_->samples())),
        depth_consumer_(std::make_unique<DepthConsumer>(name_ + ".depth_consumer", depth_->frames(), *pool_)) {}

  std::string_view name() const override { return name_; }
  std::string_view kind() const override { return "d435i"; }

  core::InitStatus register_tasks(rtos_sim::Executive& executive) override {
    // Start-up: what the camera says about itself, with documented defaults for any bad table.
    const d4::DeviceCalibration calibration =
        d4::read_device_calibration(*parts_.usb, depth_config_.control_interface, depth_config_.width,
                                    depth_config_.height, "d435i " + name_, parts_.hwm_wait);
    for (const std::string& m : calibration.messages) std::fprintf(stderr, "%s\n", m.c_str());
    calibration_fallbacks_ = calibration.fallbacks;
    imu_->set_calibration(calibration.imu);
    depth_->set_calibration(calibration.depth);
    // UVC probe/commit of the Z16 profile before streaming; the driver repeats it after a replug.
    if (const core::Status started = depth_->start_stream(); !started.ok()) {
      return core::InitError{started.code(), "d435i " + name_ + ": UVC probe/commit failed: " + started.what()};
    }
    STRATA_CHECK(add_periodic_task(executive, *imu_, kImuPeriod, kImuPriority, kImuCost));
    STRATA_CHECK(add_periodic_task(executive, *depth_, kDepthPeriod, kDepthPriority, kDepthCost));
    STRATA_CHECK(add_periodic_task(executive, *imu_consumer_, kConsumerPeriod, kConsumerPriority, kConsumerCost));
    STRATA_CHECK(add_periodic_task(executive, *depth_consumer_, kConsumerPeriod, kConsumerPriority, kConsumerCost));
    return core::Ok{};
  }

  DeviceHealth health() const override {
    const d4::D435iImuStats i = imu_->stats();
    const d4::DepthStreamStats d = depth_->stats();
    DeviceHealth h;
    h.samples = i.accel_samples + i.gyro_samples + d.frames;
    h.drops = i.queue_drops + d.queue_drops + d.lost_frames + d.pool_exhausted;
    h.errors = i.malformed_reports + i.read_errors + i.enable_failures + d.short_frames + d.oversize_frames +
               d.error_frames + d.bad_headers + d.read_errors + d.start_failures + d.stalls + calibration_fallbacks_;
    h.connected = parts_.hid->connected() && parts_.usb->connected() && d.frames > 0;
    const DepthRecordTap& tap = depth_consumer_->record_tap();
    const RecordStream* streams[] = {imu_tap_.stream, tap.images, tap.infos};
    h.record_drops = record_drops(streams);
    return h;
  }

  // Start-up: /<name>/imu (sensor_msgs/msg/Imu, both sensors), /<name>/image (16UC1 depth) and
  // /<name>/camera_info (the depth intrinsics the device reported).
  core::InitStatus attach_recorder(Recorder& recorder) {
    const std::size_t imu_bytes =
        core::ros2::encoded_size(imu_message(name_, core::Timestamp{}, ImuField::angular_velocity, 0, 0, 0));
    STRATA_TRY(imu_stream, recorder.add_stream(name_ + ".imu", kRecordImuSlots, imu_bytes));
    STRATA_TRY(imu_channel, recorder.add_channel<core::ros2::Imu>("/" + name_ + "/imu"));
    imu_tap_ = ImuRecordTap{imu_stream, imu_channel, name_};
    imu_consumer_->set_on_item(&record_imu, &imu_tap_);

    core::ros2::Image empty;
    empty.header.frame_id = name_;
    empty.encoding = "16UC1";
    const std::size_t image_bytes = core::ros2::encoded_size(empty) + depth_config_.frame_bytes();
    const std::size_t info_bytes = core::ros2::encoded_size(camera_info_message(name_, {}, 0, 0, 0, 0, 0, 0));
    DepthRecordTap tap;
    tap.frame_id = name_;
    tap.calibration = &depth_->calibration();
    STRATA_TRY(images, recorder.add_stream(name_ + ".image", kRecordImageSlots, image_bytes));
    STRATA_TRY(infos, recorder.add_stream(name_ + ".camera_info", kRecordInfoSlots, info_bytes));
    STRATA_TRY(image_channel, recorder.add_channel<core::ros2::Image>("/" + name_ + "/image"));
    STRATA_TRY(info_channel, recorder.add_channel<core::ros2::CameraInfo>("/" + name_ + "/camera_info"));
    tap.images = images;
    tap.infos = infos;
    tap.image_channel = image_channel;
    tap.info_channel = info_channel;
    depth_consumer_->set_record_tap(tap, pool_->bytes_each() / 2);
    return core::Ok{};
  }

  // Start-up: the depth frames also go to the mapper (the camera at its mount).
  core::InitStatus attach_mapping(MappingTask& mapping, const sim::SensorMount& mount) {
    STRATA_CHECK(mapping.set_depth(sim::T_body_sensor(mount), depth_config_.frame_bytes()));
    depth_consumer_->set_mapping(mapping, depth_->calibration());
    return core::Ok{};
  }

  void shutdown() override {}

 private:
  std::string name_;
  Parts parts_;
  std::unique_ptr<core::BufferPool> pool_;
  d4::DepthStreamConfig depth_config_;
  std::unique_ptr<d4::D435iImuDriver> imu_;
  std::unique_ptr<d4::D435iDepthDriver> depth_;
  std::unique_ptr<ImuConsumer> imu_consumer_;
  std::unique_ptr<DepthConsumer> depth_consumer_;
  std::uint64_t calibration_fallbacks_ = 0;  // set at start-up, read by health()
  ImuRecordTap imu_tap_;
};

}  // namespace

core::InitResult<std::unique_ptr<DeviceRuntime>> make_d435i_device(const DeviceConfig& config,
                                                                   const DeviceContext& context) {
  const ConfigReader r(context.source, "devices." + config.name);
  const YAML::Node& s = config.settings;
  STRATA_CHECK(r.only_keys(s, {"width", "height", "fps", "accel_rate_hz", "gyro_rate_hz", "serial", "mount",
                               "depth_units_um"}));
  // Sim only: the emulated device's depth unit (the real one reports its own).
  STRATA_TRY(depth_units_um, r.integer_or(s, "depth_units_um", 1000, 100, 10000));
  STRATA_TRY(width, r.integer_or(s, "width", 848, 256, 1280));
  STRATA_TRY(height, r.integer_or(s, "height", 480, 144, 720));
  STRATA_TRY(fps, r.integer_or(s, "fps", 30, 6, 90));
  STRATA_TRY(accel_rate, r.integer_or(s, "accel_rate_hz", 250, 63, 250));
  STRATA_TRY(gyro_rate, r.integer_or(s, "gyro_rate_hz", 400, 200, 400));
  STRATA_TRY(serial, r.string_or(s, "serial", ""));
  if (accel_rate != 63 && accel_rate != 250) return r.error(s["accel_rate_hz"], "accel_rate_hz", "must be 63 or 250");
  if (gyro_rate != 200 && gyro_rate != 400) return r.error(s["gyro_rate_hz"], "gyro_rate_hz", "must be 200 or 400");
  d4::D435iImuConfig imu_config;
  imu_config.accel_rate_hz = static_cast<int>(accel_rate);
  imu_config.gyro_rate_hz = static_cast<int>(gyro_rate);
  d4::DepthStreamConfig depth_config;
  depth_config.width = static_cast<std::uint16_t>(width);
  depth_config.height = static_cast<std::uint16_t>(height);
  depth_config.fps = static_cast<int>(fps);

  // Looking forward from the nose by default; `mount` places the depth optical frame (x right, y down,
  // z forward).
  sim::SensorMount nose;
  nose.q_body_sensor = q_body_forward_optical();
  nose.p_body_sensor_m = Eigen::Vector3d(0.15, 0.0, 0.0);
  STRATA_TRY(mount, read_mount(r, s, nose));

  auto pool = std::make_unique<core::BufferPool>();
  STRATA_CHECK(pool->init(kDepthBuffers, depth_config.frame_bytes(), ("d435i depth " + config.name).c_str()));

  // HID reports are 32 bytes at up to 650 a second; a bulk IN payload is one whole depth frame.
  constexpr IoBudget kHidIo{128, 256};
  const IoBudget usb_io{64, 2048, 4, depth_config.frame_bytes() + 1024};
  DeviceIo io(config, context);
  Parts parts;
  if (io.replaying()) {
    STRATA_TRY(hid, io.replay_hid("hid"));
    STRATA_TRY(usb, io.replay_usb("usb"));
    parts.hid = std::move(hid);
    parts.usb = std::move(usb);
  } else if (context.backend == Backend::sim) {
    sim::D435iEmulatorConfig emulator_config;
    emulator_config.width = depth_config.width;
    emulator_config.height = depth_config.height;
    emulator_config.fps = depth_config.fps;
    emulator_config.seed = context.seed;
    emulator_config.require_commit = true;
    emulator_config.depth_units_um = static_cast<std::uint32_t>(depth_units_um);
    if (context.scenario) {
      // The IMU sits beside the depth camera with the same axes (the module's IMU values are reported
      // in the depth frame's axes).
      sim::D435iScene scene;
      scene.scene = context.scenario->scene();
      scene.depth_mount = mount;
      scene.imu_mount = mount;
      scene.imu_mount.p_body_sensor_m += mount.q_body_sensor * Eigen::Vector3d(-0.0107, 0.0, 0.0);  // the D435i's IMU offset
      emulator_config.scene = scene;
    }
    parts.emulator = std::make_unique<sim::D435iEmulator>(emulator_config);
    parts.hid = std::make_unique<hal::soft::SoftHidDevice>("sim:" + config.name + ".hid", *context.clock, *parts.emulator);
    parts.usb = std::make_unique<hal::soft::SoftUsbDevice>("sim:" + config.name + ".usb", *context.clock, *parts.emulator);
  } else {
    auto hid = hal::linux_backend::open_hid(hal::HidConfig{kIntelVendorId, kD435iProductId, -1});
    if (!hid.ok()) return core::InitError{hid.error().code, "d435i " + config.name + ": " + hid.error().message};
    auto usb = hal::linux_backend::open_usb(hal::UsbConfig{kIntelVendorId, kD435iProductId, serial});
    if (!usb.ok()) return core::InitError{usb.error().code, "d435i " + config.name + ": " + usb.error().message};
    parts.hid = std::move(hid).value();
    parts.usb = std::move(usb).value();
    parts.hwm_wait = sleep_ms;
  }
  STRATA_TRY(hid, io.tap(std::move(parts.hid), "hid", kHidIo));
  STRATA_TRY(usb, io.tap(std::move(parts.usb), "usb", usb_io));
  parts.hid = std::move(hid);
  parts.usb = std::move(usb);
  auto device = std::make_unique<D435iDevice>(config.name, std::move(parts), std::move(pool), *context.clock, imu_config,
                                              depth_config);
  if (context.recorder) STRATA_CHECK(device->attach_recorder(*context.recorder));
  if (context.mapping && context.mapping_config.depth == config.name) STRATA_CHECK(device->attach_mapping(*context.mapping, mount));
  return std::unique_ptr<DeviceRuntime>(std::move(device));
}

}  // namespace strata::apps

#include "gimbal_device.hpp"

#include <algorithm>
#include <atomic>

#include "strata/apps/device_io.hpp"
#include "strata/apps/mapping/mapping_task.hpp"
#include "strata/apps/mount_config.hpp"
#include "strata/apps/sim_scenario.hpp"
#include "strata/sim/world_camera.hpp"
#include "strata/apps/record_messages.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/core/buffer_pool.hpp"
#include "strata/drivers/gimbal/camera_frames.hpp"
#include "strata/drivers/gimbal/gimbal_driver.hpp"
#include "strata/hal/linux/can.hpp"
#include "strata/hal/linux/video.hpp"
#include "strata/hal/soft/soft_can_bus.hpp"
#include "strata/hal/soft/soft_video_source.hpp"
#include "strata/sim/dronecan_gimbal_emulator.hpp"
#include "strata/sim/test_pattern_camera.hpp"

namespace strata::apps {

namespace {
namespace gb = drivers::gimbal;

constexpr int kGimbalPriority = 18;
constexpr int kConsumerPriority = 10;
constexpr core::Duration kGimbalPeriod = core::Duration::milliseconds(5);
constexpr core::Duration kGimbalCost = core::Duration::microseconds(25);
constexpr core::Duration kCameraPeriod = core::Duration::milliseconds(20);
constexpr core::Duration kConsumerPeriod = core::Duration::milliseconds(50);
constexpr core::Duration kConsumerCost = core::Duration::microseconds(10);
constexpr std::size_t kFrameBuffers = 6;  // pending + queue + one being consumed, at 2 fps
constexpr core::Duration kSimCameraLatency = core::Duration::milliseconds(40);
// The consumer runs every 50 ms and the recorder every 20 ms: 4 slots keep every frame up to 40 fps.
constexpr std::size_t kRecordImageSlots = 4;
constexpr std::size_t kRecordSmallSlots = 16;  // camera info and attitude, two per frame

// The camera's calibration (config `intrinsics:`), pixels and plumb_bob coefficients; fx = 0: unknown.
struct CameraIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3
};

// Where the frame consumer records each frame, when recording is on: the image, its camera info (the
// configured intrinsics, or ROS's "uncalibrated" when there are none) and the gimbal attitude it was
// paired with.
struct FrameRecordTap {
  RecordStream* images = nullptr;
  RecordStream* small = nullptr;
  std::uint16_t image_channel = 0;
  std::uint16_t info_channel = 0;
  std::uint16_t attitude_channel = 0;
  std::string_view frame_id;
  CameraIntrinsics intrinsics;
};

// The ROS image encoding of the packed formats the camera path uses.
std::string_view ros_encoding(std::uint32_t pixel_format) {
  if (pixel_format == hal::fourcc('R', 'G', 'B', '3')) return "rgb8";
  if (pixel_format == hal::fourcc('G', 'R', 'E', 'Y')) return "mono8";
  if (pixel_format == hal::fourcc('Z', '1', '6', ' ')) return "16UC1";
  return "yuv422_yuy2";
}

// Takes paired frames until the mapper takes over that role, releasing each buffer to the pool.
class FrameConsumer final : public core::Task {
 public:
  FrameConsumer(std::string name, gb::GimbalCameraFrames::Queue& queue, core::BufferPool& pool)
      : name_(std::move(name)), queue_(queue), pool_(pool) {}
  std::string_view name() const override { return name_; }
  void step(core::Timestamp) override {
    gb::GimbalCameraFrame f;
    while (queue_.try_pop(f)) {
      if (mapping_) hand_to_mapper(f);
      if (tap_.images) record(f);
      (void)pool_.release(f.frame.buffer);
      frames_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  void set_record_tap(const FrameRecordTap& tap) { tap_ = tap; }  // start-up only
  void set_mapping(MappingTask& mapping) { mapping_ = &mapping; }  // start-up only
  const FrameRecordTap& record_tap() const { return tap_; }

 private:
  void record(const gb::GimbalCameraFrame& f) {
    const hal::VideoFrame& v = f.frame;
    const core::Timestamp t = v.capture_time;
    const core::ros2::Header header{core::ros2::to_ros_time(t), tap_.frame_id};
    const std::span<const std::byte> pixels = pool_.data(v.buffer);
    core::ros2::Image image;
    image.header = header;
    image.width = v.format.width;
    image.height = v.format.height;
    image.encoding = ros_encoding(v.format.pixel_format);
    image.step = v.format.height > 0 ? static_cast<std::uint32_t>(v.bytes / v.format.height) : 0;
    image.data = {reinterpret_cast<const std::uint8_t*>(pixels.data()), std::min(pixels.size(), v.bytes)};
    tap_.images->record(tap_.image_channel, t, image);
    tap_.small->record(tap_.info_channel, t,
                       camera_info_message(tap_.frame_id, t, v.format.width, v.format.height, tap_.intrinsics.fx,
                                           tap_.intrinsics.fy, tap_.intrinsics.cx, tap_.intrinsics.cy,
                                           tap_.intrinsics.distortion));
    core::ros2::PoseStamped attitude;
    attitude.header = header;
    attitude.pose.orientation = {f.q_body_camera.x, f.q_body_camera.y, f.q_body_camera.z, f.q_body_camera.w};
    tap_.small->record(tap_.attitude_channel, t, attitude);
  }

  void hand_to_mapper(const gb::GimbalCameraFrame& f) {
    const hal::VideoFrame& v = f.frame;
    const std::span<const std::byte> pixels = pool_.data(v.buffer);
    CameraFrameView view;
    view.capture = v.capture_time;
    view.width = static_cast<int>(v.format.width);
    view.height = static_cast<int>(v.format.height);
    view.pixel_format = v.format.pixel_format;
    view.stride_bytes = v.format.height > 0 ? v.bytes / v.format.height : 0;
    view.pixels = pixels.first(std::min(pixels.size(), v.bytes));
    view.q_body_camera_frd = Eigen::Quaterniond(f.q_body_camera.w, f.q_body_camera.x, f.q_body_camera.y, f.q_body_camera.z);
    mapping_->push_camera(view);
  }

  std::string name_;
  gb::GimbalCameraFrames::Queue& queue_;
  core::BufferPool& pool_;
  std::atomic<std::uint64_t> frames_{0};
  FrameRecordTap tap_;
  MappingTask* mapping_ = nullptr;
};

struct SimParts {
  std::unique_ptr<sim::DroneCanGimbalEmulator> gimbal;
  std::unique_ptr<sim::TestPatternCamera> camera;       // without a scenario
  std::unique_ptr<sim::WorldCamera> world_camera;       // with one
  hal::soft::VideoEmulator& video() { return world_camera ? static_cast<hal::soft::VideoEmulator&>(*world_camera) : *camera; }
};

class GimbalDevice final : public DeviceRuntime {
 public:
  GimbalDevice(std::string name, SimParts sim_parts, std::unique_ptr<hal::CanBus> bus,
               std::unique_ptr<hal::VideoSource> camera, std::unique_ptr<core::BufferPool> pool,
               const core::Clock& clock, const gb::GimbalDriverConfig& config)
      : name_(std::move(name)),
        sim_(std::move(sim_parts)),
        bus_(std::move(bus)),
        camera_(std::move(camera)),
        pool_(std::move(pool)),
        driver_(std::make_unique<gb::GimbalDriver>(name_ + ".gimbal", *bus_, clock, config)),
        frames_(std::make_unique<gb::GimbalCameraFrames>(name_ + ".camera", *camera_, *pool_, *driver_)),
        consumer_(std::make_unique<FrameConsumer>(name_ + ".consumer", frames_->frames(), *pool_)) {}

  std::string_view name() const override { return name_; }
  std::string_view kind() const override { return "gimbal"; }

  core::InitStatus register_tasks(rtos_sim::Executive& executive) override {
    STRATA_CHECK(driver_->start());
    // attitude_at() is not thread-safe: on threads the camera pairing must share the gimbal's CPU and
    // never preempt it mid-update, so both run in one task here.
    STRATA_CHECK(add_periodic_task(executive, *combined_, kGimbalPeriod, kGimbalPriority, kGimbalCost));
    STRATA_CHECK(add_periodic_task(executive, *consumer_, kConsumerPeriod, kConsumerPriority, kConsumerCost));
    return core::Ok{};
  }

  DeviceHealth health() const override {
    const gb::GimbalStats g = driver_->stats();
    const gb::CameraFrameStats c = frames_->stats();
    DeviceHealth h;
    h.samples = c.paired;
    h.drops = c.without_attitude + c.queue_drops + camera_->dropped_frames();
    h.errors = g.errors() + c.grab_errors;
    h.connected = g.link == gb::GimbalLink::online;
    const FrameRecordTap& tap = consumer_->record_tap();
    const RecordStream* streams[] = {tap.images, tap.small};
    h.record_drops = record_drops(streams);
    return h;
  }

  // Start-up: /<name>/image, /<name>/camera_info and /<name>/attitude (geometry_msgs/msg/PoseStamped:
  // the camera's orientation in the body frame at the frame's capture time).
  void set_intrinsics(const CameraIntrinsics& intrinsics) { intrinsics_ = intrinsics; }  // start-up, before the recorder
  core::InitStatus attach_recorder(Recorder& recorder) {
    const hal::VideoFormat& format = camera_->format();
    core::ros2::Image empty;
    empty.header.frame_id = name_;
    empty.encoding = ros_encoding(format.pixel_format);
    const std::size_t image_bytes = core::ros2::encoded_size(empty) + format.frame_bytes();
    core::ros2::PoseStamped pose;
    pose.header.frame_id = name_;
    const std::size_t small_bytes =
        std::max(core::ros2::encoded_size(camera_info_message(name_, {}, 0, 0, 0, 0, 0, 0, intrinsics_.distortion)),
                 core::ros2::encoded_size(pose));
    FrameRecordTap tap;
    tap.frame_id = name_;
    tap.intrinsics = intrinsics_;
    STRATA_TRY(images, recorder.add_stream(name_ + ".image", kRecordImageSlots, image_bytes));
    STRATA_TRY(small, recorder.add_stream(name_ + ".camera_info", kRecordSmallSlots, small_bytes));
    STRATA_TRY(image_channel, recorder.add_channel<core::ros2::Image>("/" + name_ + "/image"));
    STRATA_TRY(info_channel, recorder.add_channel<core::ros2::CameraInfo>("/" + name_ + "/camera_info"));
    STRATA_TRY(attitude_channel, recorder.add_channel<core::ros2::PoseStamped>("/" + name_ + "/attitude"));
    tap.images = images;
    tap.small = small;
    tap.image_channel = image_channel;
    tap.info_channel = info_channel;
    tap.attitude_channel = attitude_channel;
    consumer_->set_record_tap(tap);
    return core::Ok{};
  }

  // Start-up, after set_intrinsics: the frames also go to the mapper, orthorectified at the gimbal's
  // attitude from its mount.
  core::InitStatus attach_mapping(MappingTask& mapping, const sim::SensorMount& mount) {
    const hal::VideoFormat& format = camera_->format();
    mapper::PinholeCamera camera;
    camera.width_px = static_cast<int>(format.width);
    camera.height_px = static_cast<int>(format.height);
    camera.fx = intrinsics_.fx;
    camera.fy = intrinsics_.fy;
    camera.cx = intrinsics_.cx;
    camera.cy = intrinsics_.cy;
    camera.k1 = intrinsics_.distortion[0];
    camera.k2 = intrinsics_.distortion[1];
    camera.p1 = intrinsics_.distortion[2];
    camera.p2 = intrinsics_.distortion[3];
    camera.k3 = intrinsics_.distortion[4];
    STRATA_CHECK(mapping.set_camera(camera, sim::T_body_sensor(mount)));
    consumer_->set_mapping(mapping);
    return core::Ok{};
  }

  void shutdown() override {}

 private:
  // The gimbal driver every period and the camera pairing every kCameraPeriod, in one task.
  class GimbalAndCamera final : public core::Task {
   public:
    GimbalAndCamera(std::string name, core::Task& gimbal, core::Task& camera)
        : name_(std::move(name)), gimbal_(gimbal), camera_(camera) {}
    std::string_view name() const override { return name_; }
    void step(core::Timestamp now) override {
      gimbal_.step(now);
      if (now - last_camera_ >= kCameraPeriod) {
        camera_.step(now);
        last_camera_ = now;
      }
    }

   private:
    std::string name_;
    core::Task& gimbal_;
    core::Task& camera_;
    core::Timestamp last_camera_{};
  };

  std::string name_;
  SimParts sim_;
  std::unique_ptr<hal::CanBus> bus_;
  std::unique_ptr<hal::VideoSource> camera_;
  std::unique_ptr<core::BufferPool> pool_;
  std::unique_ptr<gb::GimbalDriver> driver_;
  std::unique_ptr<gb::GimbalCameraFrames> frames_;
  std::unique_ptr<FrameConsumer> consumer_;
  // Declared last: it refers to driver_ and frames_, which are initialised before it.
  std::unique_ptr<GimbalAndCamera> combined_ =
      std::make_unique<GimbalAndCamera>(name_ + ".gimbal", *driver_, *frames_);
  CameraIntrinsics intrinsics_;
};

}  // namespace

namespace {
// `intrinsics: {fx, fy, cx, cy, k1, k2, p1, p2, k3}` in pixels (distortion optional, default 0).
core::InitResult<CameraIntrinsics> read_intrinsics(const ConfigReader& r, const YAML::Node& device) {
  CameraIntrinsics k;
  const YAML::Node node = device["intrinsics"];
  if (!node) return k;
  const ConfigReader c(r.source(), r.key_path("intrinsics"));
  if (!node.IsMap()) return r.error(node, "intrinsics", "expected {fx, fy, cx, cy, k1, k2, p1, p2, k3}");
  STRATA_CHECK(c.only_keys(node, {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"}));
  if (!node["fx"]) return c.error(node, "fx", "missing (the focal length in pixels)");
  STRATA_TRY(fx, c.number_or(node, "fx", 0.0, 1.0, 1e5));
  STRATA_TRY(fy, c.number_or(node, "fy", fx, 1.0, 1e5));
  STRATA_TRY(cx, c.number_or(node, "cx", 0.0, -1e5, 1e5));
  STRATA_TRY(cy, c.number_or(node, "cy", 0.0, -1e5, 1e5));
  k = CameraIntrinsics{fx, fy, cx, cy, {}};
  const char* names[5] = {"k1", "k2", "p1", "p2", "k3"};
  for (int i = 0; i < 5; ++i) {
    STRATA_TRY(v, c.number_or(node, names[i], 0.0, -10.0, 10.0));
    k.distortion[static_cast<std::size_t>(i)] = v;
  }
  return k;
}
}  // namespace

core::InitResult<std::unique_ptr<DeviceRuntime>> make_gimbal_device(const DeviceConfig& config,
                                                                    const DeviceContext& context) {
  const ConfigReader r(context.source, "devices." + config.name);
  const YAML::Node& s = config.settings;
  STRATA_CHECK(r.only_keys(s, {"can", "video", "width", "height", "fps", "gimbal_node", "local_node", "pitch_deg", "yaw_deg",
                               "intrinsics", "mount"}));
  STRATA_TRY(intrinsics, read_intrinsics(r, s));
  STRATA_TRY(width, r.integer_or(s, "width", 1920, 16, 8192));
  STRATA_TRY(height, r.integer_or(s, "height", 1080, 16, 8192));
  STRATA_TRY(fps, r.integer_or(s, "fps", 2, 1, 120));
  STRATA_TRY(gimbal_node, r.integer_or(s, "gimbal_node", 42, 1, 127));
  STRATA_TRY(local_node, r.integer_or(s, "local_node", 10, 1, 127));
  STRATA_TRY(pitch_deg, r.number_or(s, "pitch_deg", -90.0, -120.0, 45.0));
  STRATA_TRY(yaw_deg, r.number_or(s, "yaw_deg", 0.0, -360.0, 360.0));
  STRATA_TRY(can_name, r.string_or(s, "can", "can0"));
  STRATA_TRY(video_path, r.string_or(s, "video", "/dev/video0"));
  gb::GimbalDriverConfig driver_config;
  driver_config.gimbal_node_id = static_cast<std::uint8_t>(gimbal_node);
  driver_config.local_node_id = static_cast<std::uint8_t>(local_node);
  driver_config.target_pitch_deg = pitch_deg;
  driver_config.target_yaw_deg = yaw_deg;
  const hal::VideoFormat format{static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height),
                                hal::fourcc('R', 'G', 'B', '3'), static_cast<std::uint32_t>(fps)};
  // Under the body by default.
  sim::SensorMount below;
  below.p_body_sensor_m = Eigen::Vector3d(0.0, 0.0, -0.1);
  STRATA_TRY(mount, read_mount(r, s, below));

  auto pool = std::make_unique<core::BufferPool>();
  STRATA_CHECK(pool->init(kFrameBuffers, format.frame_bytes(), ("gimbal camera " + config.name).c_str()));

  // CAN: Status is a few frames at 50 Hz; a camera frame is one whole image.
  constexpr IoBudget kCanIo{128, 128};
  const IoBudget video_io{4, format.frame_bytes() + 1024};
  DeviceIo io(config, context);
  const auto make = [&](SimParts parts, std::unique_ptr<hal::CanBus> can,
                        std::unique_ptr<hal::VideoSource> video) -> core::InitResult<std::unique_ptr<DeviceRuntime>> {
    STRATA_TRY(tapped_can, io.tap(std::move(can), "can", kCanIo));
    STRATA_TRY(tapped_video, io.tap(std::move(video), "video", video_io));
    auto device = std::make_unique<GimbalDevice>(config.name, std::move(parts), std::move(tapped_can),
                                                 std::move(tapped_video), std::move(pool), *context.clock, driver_config);
    device->set_intrinsics(intrinsics);
    if (context.recorder) STRATA_CHECK(device->attach_recorder(*context.recorder));
    if (context.mapping && context.mapping_config.camera == config.name) STRATA_CHECK(device->attach_mapping(*context.mapping, mount));
    return std::unique_ptr<DeviceRuntime>(std::move(device));
  };
  if (io.replaying()) {
    STRATA_TRY(can, io.replay_can("can"));
    STRATA_TRY(video, io.replay_video("video", format));
    return make(SimParts{}, std::move(can), std::move(video));
  }
  if (context.backend == Backend::sim) {
    SimParts parts;
    sim::GimbalEmulatorConfig gimbal_config;
    gimbal_config.node_id = driver_config.gimbal_node_id;
    gimbal_config.seed = context.seed;
    if (context.scenario) {
      // The camera renders the world at the gimbal's lagged attitude.
      gimbal_config.trajectory = &context.scenario->trajectory();
      parts.gimbal = std::make_unique<sim::DroneCanGimbalEmulator>(gimbal_config);
      sim::WorldCameraConfig camera_config;
      camera_config.scene = context.scenario->scene();
      camera_config.gimbal_mount = mount;
      // Without a calibration the rendering camera is OpenREALM's (1500 px at 1920 wide), and the log
      // says so.
      if (intrinsics.fx == 0.0) {
        intrinsics.fx = intrinsics.fy = 1500.0 * static_cast<double>(width) / 1920.0;
        intrinsics.cx = (static_cast<double>(width) - 1.0) / 2.0;
        intrinsics.cy = (static_cast<double>(height) - 1.0) / 2.0;
      }
      sim::WorldCameraIntrinsics& k = camera_config.intrinsics;
      k.width_px = static_cast<int>(width);
      k.height_px = static_cast<int>(height);
      k.fx = intrinsics.fx;
      k.fy = intrinsics.fy;
      k.cx = intrinsics.cx;
      k.cy = intrinsics.cy;
      k.k1 = intrinsics.distortion[0];
      k.k2 = intrinsics.distortion[1];
      k.p1 = intrinsics.distortion[2];
      k.p2 = intrinsics.distortion[3];
      k.k3 = intrinsics.distortion[4];
      camera_config.fps = static_cast<std::uint32_t>(fps);
      parts.world_camera = std::make_unique<sim::WorldCamera>(camera_config, parts.gimbal.get());
    } else {
      parts.gimbal = std::make_unique<sim::DroneCanGimbalEmulator>(gimbal_config);
      parts.camera = std::make_unique<sim::TestPatternCamera>(format);
    }
    auto bus = std::make_unique<hal::soft::SoftCanBus>("sim:" + can_name, *context.clock);
    STRATA_CHECK(bus->attach(*parts.gimbal));
    auto camera = std::make_unique<hal::soft::SoftVideoSource>("sim:" + video_path, *context.clock, parts.video(),
                                                               kSimCameraLatency);
    return make(std::move(parts), std::move(bus), std::move(camera));
  }
  auto bus = hal::linux_backend::open_can(hal::CanConfig{can_name});
  if (!bus.ok()) return core::InitError{bus.error().code, "gimbal " + config.name + ": " + bus.error().message};
  auto camera = hal::linux_backend::open_video(hal::VideoConfig{video_path, format});
  if (!camera.ok()) return core::InitError{camera.error().code, "gimbal " + config.name + ": " + camera.error().message};
  return make(SimParts{}, std::move(bus).value(), std::move(camera).value());
}

}  // namespace strata::apps

// Scene-mode sensor generation speed. The target: the mine roadway flight with a D435i depth
// stream at 848 x 480 x 30 fps, its IMU, the RPLIDAR and the BMI055 generated >= 10x faster than real
// time on one core. x_realtime is simulated time over wall time (for the depth path alone: frames per
// second over 30). Baseline in the same run: the world's render_depth of the same frames (depth and
// albedo) without the error model and Z16 encoding. The gimbal camera: 1920 x 1200 frames over the
// field at 100 m; x_realtime is frames per second over its 2 fps.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "strata/sim/bmi055_emulator.hpp"
#include "strata/sim/d435i_emulator.hpp"
#include "strata/sim/flights/roadway_flight.hpp"
#include "strata/sim/rplidar_emulator.hpp"
#include "strata/sim/world/field_world.hpp"
#include "strata/sim/world/mine_world.hpp"
#include "strata/sim/world_camera.hpp"

namespace {

using namespace strata;
using core::Duration;
using core::Timestamp;

struct MineScene {
  std::unique_ptr<sim::world::MineWorld> world = std::move(sim::world::MineWorld::create({}, 1)).value();
  sim::WaypointTrajectory flight = std::move(sim::roadway_flight(world->centreline_waypoints(), 2.0, 1.0)).value();
};

const MineScene& mine() {
  static const MineScene scene;
  return scene;
}

// The depth camera looks forward along the body, 10 cm ahead of its origin.
sim::D435iEmulatorConfig d435i_config() {
  sim::D435iEmulatorConfig c;
  c.width = 848;
  c.height = 480;
  c.scene = sim::D435iScene{};
  c.scene->scene = {mine().world.get(), &mine().flight};
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  c.scene->depth_mount.q_body_sensor = Eigen::Quaterniond(R);
  c.scene->depth_mount.p_body_sensor_m = {0.1, 0.0, 0.0};
  c.scene->imu_mount = c.scene->depth_mount;
  return c;
}

void report_rate(benchmark::State& state, double per_iteration_realtime) {
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * per_iteration_realtime, benchmark::Counter::kIsRate);
}

// Frames 1.07 s of flight apart, cycled, so that a run of a few hundred frames samples the whole flight
// (straight roadways, the arc and the chamber) rather than its first seconds.
double frame_time_s(std::int64_t frame) { return std::fmod(1.07 * static_cast<double>(frame), mine().flight.duration_s()); }

// The whole depth path: render, error model, Z16 payload, one frame per iteration.
void BM_D435iSceneDepthMineFlight(benchmark::State& state) {
  sim::D435iEmulator e(d435i_config());
  std::vector<std::uint8_t> z16(std::size_t{848} * 480 * 2);
  std::int64_t frame = 0;
  for (auto _ : state) {
    const double t_s = frame_time_s(frame++);
    auto status = e.render_scene_frame(Timestamp::from_seconds(t_s), z16);
    benchmark::DoNotOptimize(status);
    benchmark::ClobberMemory();
  }
  report_rate(state, 1.0 / 30.0);
}
BENCHMARK(BM_D435iSceneDepthMineFlight)->Unit(benchmark::kMillisecond);

// Baseline: World::render_depth of the same frames, with albedo, nothing else.
void BM_MineRenderDepthAndAlbedoFlight(benchmark::State& state) {
  const sim::D435iEmulator e(d435i_config());
  const sim::world::PinholeIntrinsics k = e.depth_intrinsics();
  std::vector<float> depth(std::size_t{848} * 480), albedo(depth.size());
  std::int64_t frame = 0;
  for (auto _ : state) {
    const double t_s = frame_time_s(frame++);
    auto status = mine().world->render_depth(e.T_world_depth(Timestamp::from_seconds(t_s)), k, 15.2, {depth, albedo});
    benchmark::DoNotOptimize(status);
    benchmark::ClobberMemory();
  }
  report_rate(state, 1.0 / 30.0);
}
BENCHMARK(BM_MineRenderDepthAndAlbedoFlight)->Unit(benchmark::kMillisecond);

class NullSerial final : public hal::soft::SerialTxSink {
 public:
  std::size_t send(std::span<const std::uint8_t> b, Timestamp) override {
    bytes += b.size();
    return b.size();
  }
  std::size_t bytes = 0;
};
class NullHid final : public hal::soft::HidReportSink {
 public:
  void report(std::span<const std::uint8_t>, Timestamp) override { ++reports; }
  std::size_t reports = 0;
};

// All mine sensors together, one simulated second per iteration: D435i depth (30 frames) and IMU
// (accel 250 Hz, gyro 400 Hz), RPLIDAR in Sensitivity mode (8 kSa/s ultra capsules), BMI055 at 2 kHz
// per die read from its FIFO every 5 ms.
void BM_MineFlightAllSensors(benchmark::State& state) {
  sim::D435iEmulator d435i(d435i_config());
  sim::RplidarEmulatorConfig lidar_config;
  lidar_config.scene = sim::RplidarScene{};
  lidar_config.scene->scene = {mine().world.get(), &mine().flight};
  lidar_config.scene->mount.p_body_sensor_m = {0.0, 0.0, 0.15};
  sim::RplidarEmulator lidar(lidar_config);
  sim::Bmi055EmulatorConfig imu_config;
  imu_config.motion.trajectory = &mine().flight;
  imu_config.motion.p_body_sensor_m = {0.02, 0.01, 0.0};
  sim::Bmi055Emulator bmi(imu_config);
  NullSerial line;
  NullHid hid;
  std::vector<std::uint8_t> payload(d435i.depth_payload_bytes());
  const std::uint8_t accel_on[9] = {1, 0, 0, 2, 0, 0x4D, 0x01, 0, 0};
  const std::uint8_t gyro_on[9] = {2, 0, 0, 2, 0, 0xFA, 0x00, 0, 0};
  (void)d435i.set_feature(accel_on, Timestamp{});
  (void)d435i.set_feature(gyro_on, Timestamp{});
  lidar.on_modem_lines(false, false, Timestamp{});
  const std::uint8_t express[9] = {0xA5, 0x82, 0x05, 3, 0, 0, 0, 0, static_cast<std::uint8_t>(0xA5 ^ 0x82 ^ 0x05 ^ 3)};
  lidar.on_host_bytes(express, Timestamp{});
  // BMI055: both dies in stream mode (FIFO_CONFIG_1 = 0x80), gyro at 2 kHz (BW 0x00), accel at 2 kHz (unfiltered).
  const std::uint8_t fifo_stream[2] = {0x3E, 0x80}, gyro_bw[2] = {0x10, 0x00}, accel_hbw[2] = {0x13, 0x80};
  (void)bmi.accel_bus().transaction(fifo_stream, {}, Timestamp::from_seconds(0.05));
  (void)bmi.accel_bus().transaction(accel_hbw, {}, Timestamp::from_seconds(0.05));
  (void)bmi.gyro_bus().transaction(fifo_stream, {}, Timestamp::from_seconds(0.05));
  (void)bmi.gyro_bus().transaction(gyro_bw, {}, Timestamp::from_seconds(0.05));
  std::array<std::uint8_t, 600> fifo{};
  const std::uint8_t fifo_read[1] = {0x3F | 0x80};
  const double duration_s = mine().flight.duration_s();
  Timestamp now = Timestamp::from_seconds(0.1);
  for (auto _ : state) {
    if (now.to_seconds() > duration_s - 1.0) state.SkipWithError("flight over: too many iterations");
    for (int step = 0; step < 200; ++step) {  // 5 ms steps
      now += Duration::milliseconds(5);
      (void)d435i.bulk(sim::D435iEmulator::kDepthEndpoint, payload, now);
      d435i.produce_reports(now, hid);
      lidar.produce(now, line);
      (void)bmi.accel_bus().transaction(fifo_read, std::span<std::uint8_t>(fifo.data(), 60), now);
      (void)bmi.gyro_bus().transaction(fifo_read, std::span<std::uint8_t>(fifo.data(), 60), now);
    }
  }
  state.counters["depth_frames"] = static_cast<double>(d435i.frames_sent());
  state.counters["lidar_samples"] = static_cast<double>(lidar.counters().samples);
  report_rate(state, 1.0);
}
// Up to 120 simulated seconds: the flight lasts about 215 s.
BENCHMARK(BM_MineFlightAllSensors)->Unit(benchmark::kMillisecond)->Iterations(40);

// A straight line east at 16 m/s, 100 m above the field's middle, level (the nadir gimbal camera's view).
class SurveyLine final : public sim::Trajectory {
 public:
  sim::TrajectoryPoint at(double t_s) const override {
    sim::TrajectoryPoint p;
    p.t_s = t_s;
    p.p_world_body_m = Eigen::Vector3d(40.0 + std::fmod(16.0 * t_s, 320.0), 150.0, 110.0);
    p.v_world_m_s = Eigen::Vector3d(16.0, 0.0, 0.0);
    return p;
  }
  double duration_s() const override { return 1e6; }
};

void BM_WorldCameraFieldNadir(benchmark::State& state) {
  static const auto field = std::move(sim::world::FieldWorld::create({}, 1)).value();
  const SurveyLine line;
  sim::WorldCameraConfig config;
  config.scene = {field.get(), &line};
  config.intrinsics.k1 = -0.05;  // a mild survey lens
  config.intrinsics.k2 = 0.01;
  sim::WorldCamera camera(config, nullptr);
  std::vector<std::byte> image(camera.format().frame_bytes());
  std::uint64_t frame = 0;
  for (auto _ : state) {
    camera.render(image, Timestamp::from_seconds(static_cast<double>(frame) / 2.0), frame);
    ++frame;
    benchmark::ClobberMemory();
  }
  report_rate(state, 1.0 / 2.0);
}
BENCHMARK(BM_WorldCameraFieldNadir)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

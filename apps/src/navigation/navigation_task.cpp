#include "strata/apps/navigation/navigation_task.hpp"

#include <cmath>

#include "strata/core/clock_domain.hpp"

#include "strata/apps/record_messages.hpp"
#include "strata/apps/recorder.hpp"
#include "strata/estimator/filters/dense_ekf.hpp"
#include "strata/estimator/filters/measurement.hpp"
#include "strata/estimator/fusion/delayed_fusion.hpp"
#include "strata/estimator/ins/gyro_rest_calibration.hpp"

namespace strata::apps {

namespace {

namespace est = estimator;
using Ekf = est::DenseEkf<est::kLandmarkCapacity>;
// 500 Hz after the combiner; the horizon waits 200 ms (the GNSS consumer hands fixes over every
// 100 ms, after the driver's 20 ms polling and the frame's transmission).
constexpr double kImuRate_hz = 500.0;
constexpr int kDecimation = 4;  // the BMI055's 2 kHz
constexpr std::size_t kImuCapacity = 512;
using Fusion = est::DelayedFusion<Ekf, kImuCapacity, 8>;
constexpr core::Duration kMaxDelay = core::Duration::milliseconds(200);
constexpr std::size_t kLevelSamples = 250;  // half a second at 500 Hz
constexpr double kMaxAlignAccel_m_s2 = 0.5;  // steady enough for the mean specific force to be -g
constexpr std::size_t kPoseSlots = 64;
constexpr std::int64_t kWeek_ms = 604'800'000;
constexpr double kEpochTimingSigma_s = 0.005;
constexpr std::int64_t kNavPvtFrameBytes = 100;  // 6 header, 92 payload, 2 checksum

// A fix this slow is a vehicle at rest, whose gyroscope offset can be measured (GyroRestCalibration).
constexpr double kRestSpeed_m_s = 0.3;
constexpr double kDeg = 3.14159265358979 / 180.0;

// What the filter starts from besides the fix: heading, gyroscope and accelerometer offset sigmas.
struct StartSigmas {
  double heading_rad, gyro_rad_s, accel_m_s2;
};
// Air start (no rest seen): the BMI055's datasheet offsets (±1 °/s zero-rate as 0.02 rad/s, ±70 mg
// zero-g) as one sigma. With the z offset unknown to 1 °/s the first turns are far from linear for
// the filter, and a 3° heading sigma then let it become overconfident and gate its fixes, so heading
// starts at 10°.
constexpr StartSigmas kAirStart{10.0 * kDeg, 0.02, 0.7};
// Ground start: the gyroscope's offset measured at rest (its sigma is the measurement's), the
// heading from the GNSS course, which a nose-first flight follows but for a crab in wind (3°), and
// the accelerometer taken as calibrated the way autopilots require before flight, to EKF2's
// starting 0.2 m/s² (EKF2_ABIAS_INIT). A horizontal accelerometer offset looks like a heading error
// in a turn (both turn the specific force): left at ±70 mg it makes the first turns trade one for
// the other.
constexpr StartSigmas kGroundStart{3.0 * kDeg, 0.0, 0.2};

// Starting uncertainty after alignment: roll and pitch (3°) from a half-second level.
est::VehicleMatrix initial_covariance(double p_sigma_h, double p_sigma_v, double v_sigma, const StartSigmas& start) {
  est::VehicleVector sigma;
  sigma << p_sigma_h, p_sigma_h, p_sigma_v, v_sigma, v_sigma, v_sigma, 0.05, 0.05, start.heading_rad, start.gyro_rad_s,
      start.gyro_rad_s, start.gyro_rad_s, start.accel_m_s2, start.accel_m_s2, start.accel_m_s2;
  return sigma.cwiseProduct(sigma).asDiagonal();
}

est::GyroRestCalibrationConfig rest_calibration_config() {
  est::GyroRestCalibrationConfig c;
  c.sample_rate_hz = kImuRate_hz;
  c.window_samples = static_cast<int>(kImuRate_hz);  // one-second windows
  c.min_windows = 3;
  return c;
}

void bump(std::atomic<std::uint64_t>& c, std::uint64_t n = 1) {
  c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
}

}  // namespace

struct NavigationTask::Impl {
  NavigationConfig config;
  core::SpscQueue<InertialSample, 2048> inertial;  // 0.5 s of both halves at 2 kHz
  core::SpscQueue<drivers::gnss::GnssFix, 32> fixes;
  ImuCombiner combiner{kDecimation};
  // Before take-off: the gyroscope's offset while the vehicle stands still.
  est::GyroRestCalibration gyro_rest{rest_calibration_config()};
  bool moved = false;  // a fix said the vehicle moves: the rest before take-off is over
  std::unique_ptr<Fusion> fusion;
  std::optional<est::geo::LocalGeodeticFrame> frame;
  est::Quat q_body_imu = est::Quat::Identity();
  est::Vec3 antenna_body_m = est::Vec3::Zero();
  core::Duration frame_transmission{};
  core::ClockDomainTranslator gps_clock{core::ClockDomainConfig{64, core::Duration::milliseconds(1),
                                                                core::Duration::milliseconds(50), 200.0,
                                                                core::Duration::seconds(60)}};
  std::int64_t last_itow_ms = -1, week_offset_ms = 0;
  // Alignment.
  core::RingBuffer<est::Vec3, kLevelSamples> level;  // body-frame specific force
  est::Vec3 level_sum = est::Vec3::Zero();
  est::ImuSample last_imu{};
  bool have_imu = false;
  bool have_previous_fix = false;
  core::Timestamp previous_fix_t{};
  est::Vec3 previous_fix_v = est::Vec3::Zero();
  // Output.
  RecordStream* pose_stream = nullptr;
  std::uint16_t pose_channel = 0;
  PoseQueue* pose_output = nullptr;
  core::Duration pose_period{};
  core::Timestamp next_pose{};
  // Status, read by other threads.
  std::atomic<bool> aligned{false};
  std::atomic<std::int64_t> aligned_at_ns{0};
  std::atomic<bool> gyro_calibrated{false};
  std::atomic<double> gyro_still_s{0.0};
  std::atomic<std::uint64_t> imu_samples{0}, imu_rejected{0}, fixes_seen{0}, fixes_unusable{0}, fixes_fused{0},
      fixes_rejected{0}, fixes_gated{0}, input_drops{0}, poses{0};

  void on_imu(const est::ImuSample& s);
  void on_fix(const drivers::gnss::GnssFix& fix);
  bool align(core::Timestamp epoch, const drivers::gnss::GnssFix& fix, const est::Vec3& antenna_enu, const est::Vec3& v_enu);
  core::Timestamp epoch_on_host(const drivers::gnss::GnssFix& fix);
  void publish(const est::NominalState& x);
};

core::InitResult<std::unique_ptr<NavigationTask>> NavigationTask::create(const NavigationConfig& config) {
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  est::DelayedFusionConfig fusion_config;
  fusion_config.max_delay = kMaxDelay;
  fusion_config.imu_rate_hz = kImuRate_hz;
  fusion_config.min_measurement_interval = core::Duration::milliseconds(40);  // up to 25 Hz GNSS
  impl->fusion = std::make_unique<Fusion>(fusion_config);
  STRATA_CHECK(est::check_delayed_fusion_config(fusion_config, kImuCapacity, 8));
  if (config.has_origin) {
    STRATA_TRY(frame, est::geo::LocalGeodeticFrame::create(
                          {config.origin_latitude_deg, config.origin_longitude_deg, config.origin_height_m}));
    impl->frame.emplace(std::move(frame));
  }
  impl->pose_period = core::Duration::from_seconds(1.0 / config.pose_rate_hz);
  return std::unique_ptr<NavigationTask>(new NavigationTask(std::move(impl)));
}

NavigationTask::NavigationTask(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NavigationTask::~NavigationTask() = default;

void NavigationTask::set_imu_mount(const estimator::Quat& q_body_imu) {
  impl_->q_body_imu = q_body_imu;
  // The estimator turns the IMU's samples into the body frame itself.
  est::DelayedFusionConfig c = impl_->fusion->config();
  c.ins.q_body_imu = q_body_imu;
  impl_->fusion = std::make_unique<Fusion>(c);
}
void NavigationTask::set_antenna(const estimator::Vec3& antenna_body_m, std::uint32_t receiver_baud) {
  impl_->antenna_body_m = antenna_body_m;
  // 10 bits a byte on the line (8N1).
  impl_->frame_transmission = core::Duration::nanoseconds(kNavPvtFrameBytes * 10 * 1'000'000'000LL / std::max<std::uint32_t>(receiver_baud, 1));
}

core::Timestamp NavigationTask::Impl::epoch_on_host(const drivers::gnss::GnssFix& fix) {
  const auto itow = static_cast<std::int64_t>(fix.pvt.itow_ms);
  if (last_itow_ms >= 0 && itow < last_itow_ms - kWeek_ms / 2) week_offset_ms += kWeek_ms;  // a new GPS week
  last_itow_ms = itow;
  const core::TranslatedTime t =
      gps_clock.translate(static_cast<std::uint64_t>(itow + week_offset_ms), fix.time - frame_transmission);
  return t.host;
}

core::InitStatus NavigationTask::attach_recorder(Recorder& recorder) {
  const std::size_t slot_bytes = core::ros2::encoded_size(pose_message("world", {}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()));
  STRATA_TRY(stream, recorder.add_stream("navigation.pose", kPoseSlots, slot_bytes));
  STRATA_TRY(channel, recorder.add_channel<core::ros2::PoseStamped>("/navigation/pose"));
  impl_->pose_stream = stream;
  impl_->pose_channel = channel;
  return core::Ok{};
}

void NavigationTask::set_pose_output(PoseQueue& queue) { impl_->pose_output = &queue; }

void NavigationTask::push_inertial(const InertialSample& s) {
  if (!impl_->inertial.try_push(s)) bump(impl_->input_drops);
}
void NavigationTask::push_fix(const drivers::gnss::GnssFix& fix) {
  if (!impl_->fixes.try_push(fix)) bump(impl_->input_drops);
}

void NavigationTask::step(core::Timestamp) {
  Impl& m = *impl_;
  InertialSample s;
  while (m.inertial.try_pop(s)) {
    if (s.gyro) {
      m.combiner.add_gyro(s.t, s.value);
    } else {
      m.combiner.add_accel(s.t, s.value);
    }
    est::ImuSample joined;
    while (m.combiner.pop(joined)) m.on_imu(joined);
  }
  // Fixes after the IMU: a fix is fused against the samples up to its time.
  drivers::gnss::GnssFix fix;
  while (m.fixes.try_pop(fix)) m.on_fix(fix);
  if (m.aligned.load(std::memory_order_relaxed)) {
    m.fixes_gated.store(m.fusion->ins().counters().of(est::MeasurementKind::gnss_position).gated, std::memory_order_relaxed);
  }
}

void NavigationTask::Impl::on_imu(const est::ImuSample& s) {
  const est::Vec3 f_body = q_body_imu * s.accel_imu_m_s2;
  if (level.full()) level_sum -= level[0];
  level.push(f_body);
  level_sum += f_body;
  last_imu = s;
  have_imu = true;
  if (!aligned.load(std::memory_order_relaxed)) {
    if (!moved) gyro_rest.add(s);
    return;
  }
  if (fusion->add_imu(s)) {
    bump(imu_samples);
  } else {
    bump(imu_rejected);
  }
  const est::NominalState& x = fusion->output_state();
  if (x.t >= next_pose) {
    publish(x);
    next_pose = x.t + pose_period;
  }
}

void NavigationTask::Impl::on_fix(const drivers::gnss::GnssFix& fix) {
  bump(fixes_seen);
  const drivers::gnss::NavPvt& p = fix.pvt;
  if (!p.gnss_fix_ok || p.fix_type != drivers::gnss::FixType::fix_3d || p.invalid_llh) {
    bump(fixes_unusable);
    return;
  }
  if (!frame) {  // the first good fix is the origin
    auto created = est::geo::LocalGeodeticFrame::create({p.latitude_deg, p.longitude_deg, p.height_ellipsoid_m});
    if (!created.ok()) {
      bump(fixes_unusable);
      return;
    }
    frame.emplace(std::move(created).value());
  }
  const core::Result<est::Vec3> antenna = frame->wgs84_to_enu({p.latitude_deg, p.longitude_deg, p.height_ellipsoid_m});
  if (!antenna.ok()) {
    bump(fixes_unusable);
    return;
  }
  const est::Vec3 v_enu(p.velocity_east_mps, p.velocity_north_mps, -p.velocity_down_mps);
  if (!moved && v_enu.norm() > kRestSpeed_m_s) {
    moved = true;
    gyro_rest.interrupt();
  }
  const core::Timestamp epoch = epoch_on_host(fix);
  if (!aligned.load(std::memory_order_relaxed)) {
    if (!align(epoch, fix, antenna.value(), v_enu)) {
      have_previous_fix = true;
      previous_fix_t = epoch;
      previous_fix_v = v_enu;
    }
    return;
  }
  est::GnssPositionObservation g;
  g.antenna_world_m = antenna.value();
  // hAcc is the horizontal 1-sigma radius. The epoch's time on the host is known to within the driver's
  // polling (a few ms): at speed that is position, added to each axis.
  const double h2 = p.horizontal_accuracy_m * p.horizontal_accuracy_m, v2 = p.vertical_accuracy_m * p.vertical_accuracy_m;
  const est::Vec3 timing_m = v_enu * kEpochTimingSigma_s;
  g.covariance_m2 = est::Vec3(h2 / 2.0 + timing_m.x() * timing_m.x(), h2 / 2.0 + timing_m.y() * timing_m.y(),
                              v2 + timing_m.z() * timing_m.z())
                        .asDiagonal();
  g.antenna_body_m = antenna_body_m;
  if (fusion->add_measurement({epoch, est::chi2_quantile_999(3), g})) {
    bump(fixes_fused);
  } else {
    bump(fixes_rejected);
  }
}

bool NavigationTask::Impl::align(core::Timestamp epoch, const drivers::gnss::GnssFix& fix, const est::Vec3& antenna_enu,
                                 const est::Vec3& v_enu) {
  const double speed_h = std::hypot(v_enu.x(), v_enu.y());
  if (!have_imu || !level.full() || speed_h < config.align_speed_m_s || !have_previous_fix) return false;
  const double dt = (epoch - previous_fix_t).to_seconds();
  if (dt <= 0.0 || dt > 1.0 || (v_enu - previous_fix_v).norm() / dt > kMaxAlignAccel_m_s2) return false;
  // Steady flight: the mean specific force is the reaction to gravity, so it gives roll and pitch;
  // the nose points along the course.
  const est::Vec3 f = level_sum / static_cast<double>(level.size());
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
  const double yaw = std::atan2(v_enu.y(), v_enu.x());
  est::NominalState x;
  x.t = last_imu.t;
  x.q_world_body = (Eigen::AngleAxisd(yaw, est::Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, est::Vec3::UnitY()) *
                    Eigen::AngleAxisd(roll, est::Vec3::UnitX()))
                       .normalized();
  x.v_world_body_m_s = v_enu;
  // The offset measured at rest, when there was a rest (a ground start).
  const bool calibrated = gyro_rest.calibrated();
  StartSigmas start = kAirStart;
  if (calibrated) {
    x.gyro_bias_rad_s = q_body_imu * gyro_rest.offset().rate_rad_s;
    start = kGroundStart;
    start.gyro_rad_s = gyro_rest.offset().sigma_rad_s;
  }
  // The fix is older than the latest IMU sample: carried forward at its velocity.
  x.p_world_body_m = antenna_enu - x.q_world_body * antenna_body_m + v_enu * (last_imu.t - epoch).to_seconds();
  const drivers::gnss::NavPvt& p = fix.pvt;
  const est::VehicleMatrix P0 = initial_covariance(std::max(p.horizontal_accuracy_m, 0.5), std::max(p.vertical_accuracy_m, 0.5),
                                                   std::max(p.speed_accuracy_mps, 0.2), start);
  if (!fusion->initialize(x, P0).ok()) return false;
  aligned.store(true, std::memory_order_relaxed);
  aligned_at_ns.store(x.t.ns, std::memory_order_relaxed);
  gyro_calibrated.store(calibrated, std::memory_order_relaxed);
  gyro_still_s.store(calibrated ? gyro_rest.offset().still_s : 0.0, std::memory_order_relaxed);
  next_pose = x.t;
  return true;
}

void NavigationTask::Impl::publish(const est::NominalState& x) {
  bump(poses);
  if (pose_output != nullptr && !pose_output->try_push(TimedPose{x.t, x.p_world_body_m, x.q_world_body})) bump(input_drops);
  if (pose_stream == nullptr) return;
  pose_stream->record(pose_channel, x.t, pose_message("world", x.t, x.p_world_body_m, x.q_world_body));
}

NavigationStatus NavigationTask::status() const {
  const Impl& m = *impl_;
  NavigationStatus s;
  s.aligned = m.aligned.load(std::memory_order_relaxed);
  s.aligned_at = core::Timestamp{m.aligned_at_ns.load(std::memory_order_relaxed)};
  s.imu_samples = m.imu_samples.load(std::memory_order_relaxed);
  s.imu_rejected = m.imu_rejected.load(std::memory_order_relaxed);
  s.fixes = m.fixes_seen.load(std::memory_order_relaxed);
  s.fixes_unusable = m.fixes_unusable.load(std::memory_order_relaxed);
  s.fixes_fused = m.fixes_fused.load(std::memory_order_relaxed);
  s.fixes_rejected = m.fixes_rejected.load(std::memory_order_relaxed);
  s.fixes_gated = m.fixes_gated.load(std::memory_order_relaxed);
  s.input_drops = m.input_drops.load(std::memory_order_relaxed);
  s.poses = m.poses.load(std::memory_order_relaxed);
  s.gyro_calibrated = m.gyro_calibrated.load(std::memory_order_relaxed);
  s.gyro_still_s = m.gyro_still_s.load(std::memory_order_relaxed);
  return s;
}

}  // namespace strata::apps

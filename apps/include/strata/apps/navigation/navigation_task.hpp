#pragma once
// Inertial navigation in the daemon (config `navigation:`): the IMU's samples and the GNSS fixes, as
// their devices' consumer tasks hand them over through lock-free queues, go into the estimator's
// delayed-horizon EKF (estimator/fusion/delayed_fusion.hpp), and the pose comes out at pose_rate_hz,
// into the log as /navigation/pose (geometry_msgs/msg/PoseStamped, T_world_body, frame "world":
// local ENU at the origin).
//
// Fix times: a fix reaches the host after its epoch, late by the frame's transmission and by when the
// driver happened to read it. Its epoch (GPS time of week) is mapped onto the host clock through the
// lower envelope of (arrival - epoch) (core/clock_domain.hpp), after the transmission time at the
// receiver's baud is taken off, so the fix is fused at its epoch: at 16 m/s every 10 ms is 16 cm.
//
// Gyroscope offset: until a fix shows the vehicle moving, the IMU's samples measure the gyroscope's
// turn-on offset whenever it stands still (estimator/ins/gyro_rest_calibration.hpp); the alignment
// starts the filter from it. Without that rest the filter starts from the datasheet's ±1 °/s and a
// wider heading sigma, and learns the offset in the turns, its heading wandering on the lines before.
//
// Alignment: roll and pitch come from the mean specific force over the last half second and heading
// from the GNSS course, once the vehicle moves faster than align_speed_m_s at a steady velocity (a
// survey or roadway flight flies nose first; a hover does not align, and reports so). Position and
// velocity come from that fix. From then on every fix is fused as the antenna's position (with its
// lever arm), behind a chi-square gate.
//
// Everything after start-up is fixed-size: the estimator's buffers, the queues, the combiner.
#include <atomic>
#include <memory>
#include <optional>

#include "strata/apps/config.hpp"
#include "strata/apps/navigation/imu_combiner.hpp"
#include "strata/apps/pose_feed.hpp"
#include "strata/apps/record_stream.hpp"
#include "strata/core/spsc_queue.hpp"
#include "strata/core/task.hpp"
#include "strata/drivers/gnss/gnss_driver.hpp"
#include "strata/estimator/geo/local_geodetic_frame.hpp"

namespace strata::apps {

class Recorder;

// One sample of either half of an IMU, as its device hands it over (sensor frame, SI units).
struct InertialSample {
  core::Timestamp t;
  bool gyro = false;
  estimator::Vec3 value = estimator::Vec3::Zero();
};

struct NavigationStatus {
  bool aligned = false;
  core::Timestamp aligned_at{};
  std::uint64_t imu_samples = 0;     // joined samples given to the estimator
  std::uint64_t imu_rejected = 0;    // refused by the estimator (NaN, clipped, time backwards)
  std::uint64_t fixes = 0;           // received
  std::uint64_t fixes_unusable = 0;  // no 3-D fix, invalid position, or outside the local frame
  std::uint64_t fixes_fused = 0;     // handed to the estimator after alignment
  std::uint64_t fixes_rejected = 0;  // refused by the fusion horizon: older than it, or its queue full
  std::uint64_t fixes_gated = 0;     // outside the chi-square gate when their time came
  std::uint64_t input_drops = 0;     // a hand-over queue was full
  std::uint64_t poses = 0;           // published
  bool gyro_calibrated = false;      // the gyroscope offset was measured at rest before the alignment
  double gyro_still_s = 0.0;         // over this long a rest
};

class NavigationTask final : public core::Task {
 public:
  static core::InitResult<std::unique_ptr<NavigationTask>> create(const NavigationConfig& config);
  ~NavigationTask() override;

  // Start-up, from the devices the config names: the IMU's and the antenna's mounts on the body.
  void set_imu_mount(const estimator::Quat& q_body_imu);
  void set_antenna(const estimator::Vec3& antenna_body_m, std::uint32_t receiver_baud);
  // Start-up: the pose stream into the log.
  core::InitStatus attach_recorder(Recorder& recorder);
  // Start-up: where each published pose also goes (the mapper); full queue: counted in input_drops.
  void set_pose_output(PoseQueue& queue);

  // The devices' consumer tasks (one producer each).
  void push_inertial(const InertialSample& s);
  void push_fix(const drivers::gnss::GnssFix& fix);

  std::string_view name() const override { return "navigation"; }
  void step(core::Timestamp now) override;

  // Safe to read from another thread (counters only).
  NavigationStatus status() const;

 private:
  struct Impl;
  explicit NavigationTask(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata::apps

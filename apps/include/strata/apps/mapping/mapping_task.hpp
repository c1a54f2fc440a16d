#pragma once
// The tiled map in the daemon (config `mapping:`): the named devices' consumer tasks hand their
// samples over through lock-free queues (frames copied into the mapper's own buffer pools), the pose
// source (navigation or, in simulation, the truth) hands over T_world_body, and each step integrates
// every sample whose capture time the pose history covers, at the pose of that time:
//  - a lidar revolution: each return de-skewed at its own time, traced into occupancy;
//  - a depth frame: into elevation and occupancy (mapper/tile_map.hpp);
//  - a gimbal frame: orthorectified onto the DSM (or the configured ground plane).
// A sample waits for its pose for at most kPoseWait (the source stalled) and is then dropped and
// counted; before the first pose (the navigation not aligned yet) it is dropped and counted at once. The working set follows the vehicle (prefetch); dirty tiles go to the store at
// least every flush_period_s through the tile I/O task, and all of them at finish().
// Everything after start-up is fixed-size: queues, pools, the pose history, the tile pool.
#include <memory>
#include <optional>
#include <span>

#include <Eigen/Geometry>

#include "strata/apps/config.hpp"
#include "strata/apps/pose_feed.hpp"
#include "strata/core/task.hpp"
#include "strata/drivers/rplidar/scan.hpp"
#include "strata/mapper/camera_model.hpp"
#include "strata/mapper/geodetic_anchor.hpp"
#include "strata/mapper/tile_map.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::apps {

// A depth frame as the device's consumer sees it: Z16 counts, rectified pinhole intrinsics.
struct DepthFrameView {
  core::Timestamp capture{};
  int width = 0, height = 0;
  double depth_unit_m = 0.001;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  std::span<const std::byte> z16;
};

// A gimbal camera frame with the gimbal attitude at its capture time.
struct CameraFrameView {
  core::Timestamp capture{};
  int width = 0, height = 0;
  std::uint32_t pixel_format = 0;  // RGB3, YUYV or GREY (hal/video_source.hpp fourcc)
  std::size_t stride_bytes = 0;
  std::span<const std::byte> pixels;
  Eigen::Quaterniond q_body_camera_frd = Eigen::Quaterniond::Identity();  // the gimbal's report: camera FRD in body FRD
};

struct MappingStatus {
  std::uint64_t poses = 0;
  std::uint64_t scans = 0, depth_frames = 0, camera_frames = 0;  // integrated
  std::uint64_t input_drops = 0;       // a hand-over queue or frame pool was full
  std::uint64_t no_pose = 0;           // waited kPoseWait without a pose covering them
  std::uint64_t pose_too_old = 0;      // older than the pose history
  std::uint64_t pose_gap = 0;          // between two poses too far apart
  std::uint64_t bad_frames = 0;        // wrong size or pixel format for the configured device
  std::uint64_t returns_without_echo = 0;  // lidar samples with no return (not traced: dark or far)
  mapper::TileMapCounters map{};
  mapper::TilePoolCounters pool{};
  std::size_t tile_slots = 0;      // tiles the budget holds in memory
  std::size_t resident_bytes = 0;  // the tile pool's memory, all of it allocated at start-up
};

class MappingTask final : public core::Task {
 public:
  // How long a sample waits for a pose covering its capture time.
  static constexpr core::Duration kPoseWait = core::Duration::seconds(1);

  // Opens (or reopens, after a restart) the map directory and preallocates the tile pool.
  static core::InitResult<std::unique_ptr<MappingTask>> create(const MappingConfig& config,
                                                               const std::optional<mapper::GeodeticAnchor>& anchor);
  ~MappingTask() override;

  // Start-up, from the devices the config names (T_body_sensor: the sensor frame in the body, FLU).
  void set_lidar(const Eigen::Isometry3d& T_body_lidar, double max_range_m);
  core::InitStatus set_depth(const Eigen::Isometry3d& T_body_camera_optical, std::size_t max_frame_bytes);
  // T_body_gimbal: where the gimbal sits (its rotation as mounted); the camera's attitude comes with
  // each frame. The intrinsics must be known: orthorectification needs them.
  core::InitStatus set_camera(const mapper::PinholeCamera& camera, const Eigen::Isometry3d& T_body_gimbal);

  // The pose source's queue (one producer).
  PoseQueue& pose_input();
  // The devices' consumer tasks, one producer each.
  void push_scan(const drivers::rplidar::Revolution& revolution);
  void push_depth(const DepthFrameView& frame);
  void push_camera(const CameraFrameView& frame);

  std::string_view name() const override { return "mapper"; }
  void step(core::Timestamp now) override;
  // The tile pool's I/O side, run as its own low-priority task.
  core::Task& io_task();

  // After the tasks have stopped: integrates what is still queued and covered by poses, then writes
  // every dirty tile and waits for the disk.
  core::InitStatus finish();
  // After the tasks have stopped (plain counters).
  MappingStatus status() const;
  mapper::TileStore& store();

 private:
  struct Impl;
  explicit MappingTask(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The camera's frame in the body (FLU) from the gimbal's report (camera FRD, x along the optical
// axis, in body FRD), as the optical frame (x right, y down, z forward) the mapper projects with.
Eigen::Isometry3d T_body_camera_optical(const Eigen::Isometry3d& T_body_gimbal, const Eigen::Quaterniond& q_body_camera_frd);

}  // namespace strata::apps

#include "strata/apps/mapping/mapping_task.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "strata/apps/mapping/pose_history.hpp"
#include "strata/core/buffer_pool.hpp"
#include "strata/core/spsc_queue.hpp"
#include "strata/hal/video_source.hpp"
#include "strata/mapper/tile_io_task.hpp"

namespace strata::apps {

namespace {

namespace rp = drivers::rplidar;

constexpr std::size_t kScanQueue = 4;      // 400 ms of revolutions at 10 Hz
constexpr std::size_t kDepthFrames = 4;    // 130 ms at 30 fps: the mapper runs every 20 ms
constexpr std::size_t kCameraFrames = 3;   // 1.5 s at 2 fps
constexpr std::size_t kTileIoPerStep = 8;
constexpr std::size_t kFlushPerStep = 2;   // dirty tiles handed to the I/O side per step while flushing

struct DepthItem {
  DepthFrameView view;  // z16 points into the mapper's pool
  core::BufferHandle buffer;
};
struct CameraItem {
  CameraFrameView view;  // RGB8 in the mapper's pool
  core::BufferHandle buffer;
};

// The RPLIDAR's beam at device angle θ (clockwise seen from above, as the unit reports it) in its own
// frame: (cos θ, -sin θ, 0).
Eigen::Vector3d beam_direction(float angle_deg) {
  const double theta = static_cast<double>(angle_deg) * std::numbers::pi / 180.0;
  return {std::cos(theta), -std::sin(theta), 0.0};
}

std::uint8_t clamp_byte(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

// Packed camera formats into RGB8 (BT.601 limited range for YUYV, as V4L2 defines it).
bool to_rgb(const CameraFrameView& f, std::span<std::byte> out) {
  const auto w = static_cast<std::size_t>(f.width), h = static_cast<std::size_t>(f.height);
  if (out.size() < w * h * 3) return false;
  auto* dst = reinterpret_cast<std::uint8_t*>(out.data());
  const auto* src = reinterpret_cast<const std::uint8_t*>(f.pixels.data());
  if (f.pixel_format == hal::fourcc('R', 'G', 'B', '3')) {
    if (f.stride_bytes < w * 3 || f.pixels.size() < f.stride_bytes * (h - 1) + w * 3) return false;
    for (std::size_t y = 0; y < h; ++y) std::memcpy(dst + y * w * 3, src + y * f.stride_bytes, w * 3);
    return true;
  }
  if (f.pixel_format == hal::fourcc('G', 'R', 'E', 'Y')) {
    if (f.stride_bytes < w || f.pixels.size() < f.stride_bytes * (h - 1) + w) return false;
    for (std::size_t y = 0; y < h; ++y) {
      for (std::size_t x = 0; x < w; ++x) std::memset(dst + (y * w + x) * 3, src[y * f.stride_bytes + x], 3);
    }
    return true;
  }
  if (f.pixel_format == hal::fourcc('Y', 'U', 'Y', 'V')) {
    if (w % 2 != 0 || f.stride_bytes < w * 2 || f.pixels.size() < f.stride_bytes * (h - 1) + w * 2) return false;
    for (std::size_t y = 0; y < h; ++y) {
      const std::uint8_t* row = src + y * f.stride_bytes;
      for (std::size_t x = 0; x < w; x += 2) {
        const int u = row[2 * x + 1] - 128, v = row[2 * x + 3] - 128;
        for (std::size_t k = 0; k < 2; ++k) {
          const int c = 298 * (row[2 * (x + k)] - 16);
          std::uint8_t* p = dst + (y * w + x + k) * 3;
          p[0] = clamp_byte((c + 409 * v + 128) >> 8);
          p[1] = clamp_byte((c - 100 * u - 208 * v + 128) >> 8);
          p[2] = clamp_byte((c + 516 * u + 128) >> 8);
        }
      }
    }
    return true;
  }
  return false;
}

}  // namespace

Eigen::Isometry3d T_body_camera_optical(const Eigen::Isometry3d& T_body_gimbal, const Eigen::Quaterniond& q_body_camera_frd) {
  const Eigen::Matrix3d R_flu_frd = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  // Optical x (right), y (down), z (forward) are the camera FRD's y, z and x.
  const Eigen::Matrix3d R_frd_optical = (Eigen::Matrix3d() << 0, 0, 1, 1, 0, 0, 0, 1, 0).finished();
  Eigen::Isometry3d T_gimbal_optical = Eigen::Isometry3d::Identity();
  T_gimbal_optical.linear() = R_flu_frd * q_body_camera_frd.normalized().toRotationMatrix() * R_frd_optical;
  return T_body_gimbal * T_gimbal_optical;
}

struct MappingTask::Impl {
  MappingConfig config;
  std::unique_ptr<mapper::TileStore> store;
  std::unique_ptr<mapper::TileMap> map;
  std::unique_ptr<mapper::TileIoTask> io;
  PoseQueue poses_in;
  PoseHistory history;
  // Lidar.
  bool lidar = false;
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  double lidar_max_range_m = 12.0;
  core::SpscQueue<rp::Revolution, kScanQueue> scans;
  rp::Revolution scan;  // the one being integrated (too large for the stack)
  bool scan_pending = false;
  std::array<float, rp::kMaxPointsPerRevolution> end_x{}, end_y{};
  std::array<std::uint8_t, rp::kMaxPointsPerRevolution> hit{};
  // Depth.
  bool depth = false;
  Eigen::Isometry3d T_body_depth = Eigen::Isometry3d::Identity();
  core::BufferPool depth_pool;
  core::SpscQueue<DepthItem, 8> depth_frames;  // more places than frames: the pool is what runs out
  DepthItem depth_item{};
  bool depth_pending = false;
  // Camera.
  bool camera = false;
  mapper::PinholeCamera intrinsics;
  Eigen::Isometry3d T_body_gimbal = Eigen::Isometry3d::Identity();
  core::BufferPool camera_pool;
  core::SpscQueue<CameraItem, 4> camera_frames;
  CameraItem camera_item{};
  bool camera_pending = false;
  // Flushing.
  core::Duration flush_period{};
  core::Timestamp next_flush{};
  bool flushing = false;
  bool started = false;
  // Counters: producers count their own drops (one producer each), the mapper the rest.
  std::atomic<std::uint64_t> scan_drops{0}, depth_drops{0}, camera_drops{0}, depth_bad{0}, camera_bad{0};
  MappingStatus s;

  void take_poses();
  // ok: integrate; not_yet: keep waiting (or drop after kPoseWait); otherwise drop and count.
  bool pose_for(core::Timestamp t, core::Timestamp now, Eigen::Isometry3d& T_world_body, bool& drop);
  void integrate_scans(core::Timestamp now);
  void integrate_depth(core::Timestamp now);
  void integrate_camera(core::Timestamp now);
  void follow_vehicle(core::Timestamp now);
};

core::InitResult<std::unique_ptr<MappingTask>> MappingTask::create(const MappingConfig& config,
                                                                   const std::optional<mapper::GeodeticAnchor>& anchor) {
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  const mapper::GridGeometry grid{config.resolution_m};
  STRATA_TRY(store, mapper::TileStore::open(config.dir, grid, anchor));
  impl->store = std::move(store);
  mapper::TileMapConfig map_config;
  map_config.grid = grid;
  map_config.pool.byte_budget = config.budget_mib << 20;
  map_config.ortho.ground_height_m = config.ground_height_m;
  map_config.depth.max_height_above_camera_m = config.depth_height_above_camera_m;
  STRATA_TRY(map, mapper::TileMap::create(map_config, *impl->store));
  impl->map = std::move(map);
  impl->io = std::make_unique<mapper::TileIoTask>(impl->map->pool(), kTileIoPerStep);
  impl->flush_period = core::Duration::from_seconds(config.flush_period_s);
  return std::unique_ptr<MappingTask>(new MappingTask(std::move(impl)));
}

MappingTask::MappingTask(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MappingTask::~MappingTask() = default;

void MappingTask::set_lidar(const Eigen::Isometry3d& T_body_lidar, double max_range_m) {
  impl_->lidar = true;
  impl_->T_body_lidar = T_body_lidar;
  impl_->lidar_max_range_m = max_range_m;
}

core::InitStatus MappingTask::set_depth(const Eigen::Isometry3d& T_body_camera_optical, std::size_t max_frame_bytes) {
  STRATA_CHECK(impl_->depth_pool.init(kDepthFrames, max_frame_bytes, "mapper depth frames"));
  impl_->depth = true;
  impl_->T_body_depth = T_body_camera_optical;
  return core::Ok{};
}

core::InitStatus MappingTask::set_camera(const mapper::PinholeCamera& camera, const Eigen::Isometry3d& T_body_gimbal) {
  if (!camera.valid()) {
    return core::InitError{core::ErrorCode::config_error,
                           "mapping: camera " + impl_->config.camera + " has no intrinsics (set its intrinsics: {fx, fy, cx, cy}); "
                           "orthorectification needs them"};
  }
  STRATA_CHECK(impl_->camera_pool.init(kCameraFrames, static_cast<std::size_t>(camera.width_px) * static_cast<std::size_t>(camera.height_px) * 3,
                                       "mapper camera frames"));
  impl_->camera = true;
  impl_->intrinsics = camera;
  impl_->T_body_gimbal = T_body_gimbal;
  return core::Ok{};
}

PoseQueue& MappingTask::pose_input() { return impl_->poses_in; }
core::Task& MappingTask::io_task() { return *impl_->io; }
mapper::TileStore& MappingTask::store() { return *impl_->store; }

void MappingTask::push_scan(const rp::Revolution& revolution) {
  if (!impl_->lidar || !impl_->scans.try_push(revolution)) impl_->scan_drops.fetch_add(1, std::memory_order_relaxed);
}

void MappingTask::push_depth(const DepthFrameView& frame) {
  Impl& m = *impl_;
  if (!m.depth) return;
  const std::size_t bytes = static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height) * 2;
  if (frame.width <= 0 || frame.height <= 0 || frame.z16.size() < bytes || bytes > m.depth_pool.bytes_each()) {
    m.depth_bad.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const core::BufferHandle h = m.depth_pool.acquire();
  if (!h.valid()) {
    m.depth_drops.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::span<std::byte> dst = m.depth_pool.data(h);
  std::memcpy(dst.data(), frame.z16.data(), bytes);
  DepthItem item{frame, h};
  item.view.z16 = dst.first(bytes);
  if (!m.depth_frames.try_push(item)) {
    (void)m.depth_pool.release(h);
    m.depth_drops.fetch_add(1, std::memory_order_relaxed);
  }
}

void MappingTask::push_camera(const CameraFrameView& frame) {
  Impl& m = *impl_;
  if (!m.camera) return;
  if (frame.width != m.intrinsics.width_px || frame.height != m.intrinsics.height_px) {
    m.camera_bad.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const core::BufferHandle h = m.camera_pool.acquire();
  if (!h.valid()) {
    m.camera_drops.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::span<std::byte> dst = m.camera_pool.data(h);
  if (!to_rgb(frame, dst)) {
    (void)m.camera_pool.release(h);
    m.camera_bad.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  CameraItem item{frame, h};
  item.view.pixel_format = hal::fourcc('R', 'G', 'B', '3');
  item.view.stride_bytes = static_cast<std::size_t>(frame.width) * 3;
  item.view.pixels = dst.first(item.view.stride_bytes * static_cast<std::size_t>(frame.height));
  if (!m.camera_frames.try_push(item)) {
    (void)m.camera_pool.release(h);
    m.camera_drops.fetch_add(1, std::memory_order_relaxed);
  }
}

void MappingTask::Impl::take_poses() {
  TimedPose p;
  while (poses_in.try_pop(p)) {
    history.add(p);
    ++s.poses;
  }
}

bool MappingTask::Impl::pose_for(core::Timestamp t, core::Timestamp now, Eigen::Isometry3d& T_world_body, bool& drop) {
  drop = false;
  switch (history.at(t, T_world_body)) {
    case PoseLookup::ok: return true;
    case PoseLookup::not_yet:
      // No pose yet at all (the navigation has not aligned): waiting would only fill the frame pools.
      if (history.empty() || now - t > kPoseWait) {
        ++s.no_pose;
        drop = true;
      }
      return false;
    case PoseLookup::too_old: ++s.pose_too_old; break;
    case PoseLookup::gap: ++s.pose_gap; break;
  }
  drop = true;
  return false;
}

void MappingTask::Impl::integrate_scans(core::Timestamp now) {
  while (scan_pending || scans.try_pop(scan)) {
    scan_pending = true;
    const std::span<const rp::ScanPoint> points = scan.view();
    if (points.empty()) {
      scan_pending = false;
      continue;
    }
    // The whole revolution must be covered: its last sample is its newest.
    Eigen::Isometry3d T_world_body;
    bool drop = false;
    if (!pose_for(points.back().time, now, T_world_body, drop)) {
      if (!drop) return;  // wait for the pose
      scan_pending = false;
      continue;
    }
    // Rays from the lidar's position at mid-revolution; each return placed at its own time's pose.
    Eigen::Isometry3d T_mid;
    if (!pose_for(points[points.size() / 2].time, now, T_mid, drop)) {
      scan_pending = false;
      continue;
    }
    const Eigen::Vector3d origin = (T_mid * T_body_lidar).translation();
    std::size_t n = 0;
    for (const rp::ScanPoint& p : points) {
      if (!(p.distance_mm > 0.0f)) {
        ++s.returns_without_echo;
        continue;
      }
      const double range_m = static_cast<double>(p.distance_mm) * 1e-3;
      if (range_m > lidar_max_range_m) continue;
      Eigen::Isometry3d T_at;
      if (!pose_for(p.time, now, T_at, drop)) continue;
      const Eigen::Vector3d end = T_at * (T_body_lidar * (range_m * beam_direction(p.angle_deg)));
      end_x[n] = static_cast<float>(end.x());
      end_y[n] = static_cast<float>(end.y());
      hit[n] = 1;
      ++n;
    }
    const mapper::PlanarRaysView rays{origin.x(), origin.y(), {end_x.data(), n}, {end_y.data(), n}, {hit.data(), n}};
    map->integrate_rays(rays, points.back().time);
    ++s.scans;
    scan_pending = false;
  }
}

void MappingTask::Impl::integrate_depth(core::Timestamp now) {
  while (depth_pending || depth_frames.try_pop(depth_item)) {
    depth_pending = true;
    const DepthFrameView& f = depth_item.view;
    Eigen::Isometry3d T_world_body;
    bool drop = false;
    if (!pose_for(f.capture, now, T_world_body, drop) && !drop) return;
    if (!drop) {
      mapper::DepthImageView image;
      image.width = f.width;
      image.height = f.height;
      image.stride_px = f.width;
      image.fx = f.fx;
      image.fy = f.fy;
      image.cx = f.cx;
      image.cy = f.cy;
      image.depth_unit_m = f.depth_unit_m;
      image.depth = {reinterpret_cast<const std::uint16_t*>(f.z16.data()), f.z16.size() / 2};
      map->integrate_depth(image, T_world_body * T_body_depth, f.capture);
      ++s.depth_frames;
    }
    (void)depth_pool.release(depth_item.buffer);
    depth_pending = false;
  }
}

void MappingTask::Impl::integrate_camera(core::Timestamp now) {
  while (camera_pending || camera_frames.try_pop(camera_item)) {
    camera_pending = true;
    const CameraFrameView& f = camera_item.view;
    Eigen::Isometry3d T_world_body;
    bool drop = false;
    if (!pose_for(f.capture, now, T_world_body, drop) && !drop) return;
    if (!drop) {
      const mapper::ColorImageView image{f.width, f.height, static_cast<int>(f.stride_bytes),
                                         {reinterpret_cast<const std::uint8_t*>(f.pixels.data()), f.pixels.size()}};
      map->integrate_ortho(image, intrinsics, T_world_body * T_body_camera_optical(T_body_gimbal, f.q_body_camera_frd), f.capture);
      ++s.camera_frames;
    }
    (void)camera_pool.release(camera_item.buffer);
    camera_pending = false;
  }
}

// The working set around the vehicle, and the periodic flush that bounds what a power cut loses.
void MappingTask::Impl::follow_vehicle(core::Timestamp now) {
  if (!history.empty()) {
    const Eigen::Vector3d& p = history.newest().p_world_body_m;
    double radius_m = config.prefetch_radius_m;
    if (radius_m <= 0.0) {
      radius_m = 15.0;  // the depth camera's and the lidar's reach, and then some
      if (camera) {
        // The camera's footprint: half its diagonal field of view at the height above the ground.
        const double ground_m = std::isnan(config.ground_height_m) ? p.z() - 100.0 : config.ground_height_m;
        const double half_diagonal = std::hypot(intrinsics.width_px / (2.0 * intrinsics.fx), intrinsics.height_px / (2.0 * intrinsics.fy));
        radius_m = std::max(radius_m, std::max(p.z() - ground_m, 10.0) * half_diagonal * 1.2);
      }
    }
    map->prefetch_around(p.x(), p.y(), radius_m);
  }
  mapper::TilePool& pool = map->pool();
  pool.poll();
  if (!started) {
    started = true;
    next_flush = now + flush_period;
  }
  if (!flushing && now >= next_flush) flushing = true;
  if (flushing) {
    pool.flush_dirty(kFlushPerStep);
    if (pool.dirty_count() == 0) {
      flushing = false;
      next_flush = now + flush_period;
    }
  }
}

void MappingTask::step(core::Timestamp now) {
  Impl& m = *impl_;
  m.take_poses();
  m.follow_vehicle(now);
  if (m.lidar) m.integrate_scans(now);
  if (m.depth) m.integrate_depth(now);
  if (m.camera) m.integrate_camera(now);
}

core::InitStatus MappingTask::finish() {
  Impl& m = *impl_;
  m.take_poses();
  // What is queued and covered by a pose still goes in; the rest is counted as without a pose (none
  // will come): "now" is past every sample's wait.
  const core::Timestamp end{std::numeric_limits<std::int64_t>::max() / 2};
  mapper::TilePool& pool = m.map->pool();
  pool.poll();
  if (m.lidar) m.integrate_scans(end);
  if (m.depth) m.integrate_depth(end);
  if (m.camera) m.integrate_camera(end);
  while (!pool.idle()) {
    pool.service_io(kTileIoPerStep);
    pool.poll();
  }
  return pool.flush_all_blocking();
}

MappingStatus MappingTask::status() const {
  const Impl& m = *impl_;
  MappingStatus s = m.s;
  s.input_drops = m.scan_drops.load(std::memory_order_relaxed) + m.depth_drops.load(std::memory_order_relaxed) +
                  m.camera_drops.load(std::memory_order_relaxed);
  s.bad_frames = m.depth_bad.load(std::memory_order_relaxed) + m.camera_bad.load(std::memory_order_relaxed);
  s.map = m.map->counters();
  s.pool = m.map->pool().counters();
  s.tile_slots = m.map->pool().slot_count();
  s.resident_bytes = m.map->pool().resident_bytes();
  return s;
}

}  // namespace strata::apps

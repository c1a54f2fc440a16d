#include "strata/apps/mine_experiment.hpp"

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>

#include "strata/apps/mount_config.hpp"
#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/mcap/reader.hpp"
#include "strata/estimator/eval/relations.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/math/so3.hpp"

namespace strata::apps {

namespace {

namespace est = estimator;
namespace ros2 = core::ros2;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string mount_yaml(const sim::SensorMount& m) {
  const Eigen::Vector3d rpy_deg = m.q_body_sensor.toRotationMatrix().eulerAngles(2, 1, 0).reverse() * kRadToDeg;
  return "{xyz_m: [" + number(m.p_body_sensor_m.x()) + ", " + number(m.p_body_sensor_m.y()) + ", " + number(m.p_body_sensor_m.z()) +
         "], rpy_deg: [" + number(rpy_deg.x()) + ", " + number(rpy_deg.y()) + ", " + number(rpy_deg.z()) + "]}";
}

// Z-Y-X roll, pitch, yaw in degrees.
Eigen::Vector3d rpy_deg(const Eigen::Quaterniond& q) { return est::euler_zyx_from_quat(q) * kRadToDeg; }

double wrap_deg(double a) { return std::remainder(a, 360.0); }

MineRunResult score(MineSensorSet set, const LidarInertialNavigator& nav, const est::eval::Trajectory& truth) {
  MineRunResult r;
  r.sensors = set;
  r.counters = nav.counters();
  double h2 = 0.0, v2 = 0.0, a2 = 0.0, roll2 = 0.0, pitch2 = 0.0, yaw2 = 0.0;
  for (const est::eval::StampedPose& e : nav.estimates()) {
    const std::optional<est::eval::StampedPose> t = est::eval::pose_at(truth, e.time);
    if (!t) continue;
    const Eigen::Vector3d d = e.p_world_body_m - t->p_world_body_m;
    h2 += d.head<2>().squaredNorm();
    v2 += d.z() * d.z();
    a2 += std::pow(Eigen::AngleAxisd(t->q_world_body.conjugate() * e.q_world_body).angle() * kRadToDeg, 2);
    const Eigen::Vector3d de = rpy_deg(e.q_world_body) - rpy_deg(t->q_world_body);
    roll2 += std::pow(wrap_deg(de.x()), 2);
    pitch2 += std::pow(wrap_deg(de.y()), 2);
    yaw2 += std::pow(wrap_deg(de.z()), 2);
    r.final_error_m = d.norm();
    ++r.estimates;
  }
  if (r.estimates == 0) return r;
  const double n = static_cast<double>(r.estimates);
  r.horizontal_rmse_m = std::sqrt(h2 / n);
  r.vertical_rmse_m = std::sqrt(v2 / n);
  r.position_rmse_m = std::sqrt((h2 + v2) / n);
  r.attitude_rmse_deg = std::sqrt(a2 / n);
  r.roll_rmse_deg = std::sqrt(roll2 / n);
  r.pitch_rmse_deg = std::sqrt(pitch2 / n);
  r.yaw_rmse_deg = std::sqrt(yaw2 / n);
  return r;
}

}  // namespace

MineRig mine_rig() {
  MineRig rig;
  rig.lidar.p_body_sensor_m = Eigen::Vector3d(0.0, 0.0, 0.12);
  rig.depth.q_body_sensor = q_body_forward_optical();
  rig.depth.p_body_sensor_m = Eigen::Vector3d(0.15, 0.0, 0.0);
  return rig;
}

std::string mine_experiment_config_yaml(const MineRig& rig, const std::filesystem::path& log_path, std::uint64_t seed, double duration_s) {
  return "backend: sim\noutput_dir: " + log_path.string() + ".out\nrun: {duration_s: " + number(duration_s) + ", seed: " + std::to_string(seed) +
         "}\nhealth: {period_ms: 1000, print: false}\nsim: {world: mine, flight: roadway}\n"
         "record: {path: " + log_path.string() + ", device_io: false}\ndevices:\n"
         "  - {name: imu0, kind: bmi055, mount: " + mount_yaml(rig.imu) + "}\n"
         "  - {name: lidar0, kind: rplidar, model: a2m8, mode: sensitivity, mount: " + mount_yaml(rig.lidar) + "}\n"
         "  - {name: depth0, kind: d435i, width: " + std::to_string(rig.depth_width) + ", height: " + std::to_string(rig.depth_height) +
         ", fps: " + std::to_string(rig.depth_fps) + ", mount: " + mount_yaml(rig.depth) + "}\n";
}

core::InitResult<MineExperiment> run_mine_experiment(const std::filesystem::path& log, const MineRig& rig,
                                                     const std::filesystem::path& trajectories_dir) {
  STRATA_TRY(reader, core::mcap::McapReader::open_file(log.string()));
  MineExperiment experiment;
  // The channels used, by topic.
  enum class Topic : std::uint8_t { imu, scan, image, camera_info, truth };
  std::vector<std::uint16_t> ids;
  std::vector<std::pair<std::uint16_t, Topic>> topic_of;
  for (const auto& c : reader.channels()) {
    const std::pair<const char*, Topic> wanted[] = {{"/imu0/imu", Topic::imu},
                                                    {"/lidar0/scan", Topic::scan},
                                                    {"/depth0/image", Topic::image},
                                                    {"/depth0/camera_info", Topic::camera_info},
                                                    {"/truth/pose", Topic::truth}};
    for (const auto& [name, topic] : wanted) {
      if (c.topic == name) {
        ids.push_back(c.id);
        topic_of.emplace_back(c.id, topic);
      }
    }
  }
  const auto has = [&](Topic t) { return std::any_of(topic_of.begin(), topic_of.end(), [&](const auto& p) { return p.second == t; }); };
  for (const auto& [t, name] : {std::pair{Topic::imu, "/imu0/imu"}, std::pair{Topic::scan, "/lidar0/scan"}, std::pair{Topic::truth, "/truth/pose"}}) {
    if (!has(t)) return core::InitError{core::ErrorCode::not_found, log.string() + ": no " + name + " channel (not a mine experiment log?)"};
  }

  // The truth first: the navigators start from its first pose.
  est::eval::Trajectory truth;
  std::vector<std::byte> scratch_storage(1 << 20);
  ros2::DecodeScratch scratch(scratch_storage);
  {
    std::vector<std::uint16_t> truth_ids;
    for (const auto& [id, t] : topic_of) {
      if (t == Topic::truth) truth_ids.push_back(id);
    }
    reader.seek(core::Timestamp{0}, core::mcap::McapReader::kEndOfTime, truth_ids);
    core::mcap::MessageView m;
    while (reader.next(m)) {
      ros2::PoseStamped p;
      if (!ros2::decode(m.data, p, scratch).ok()) {
        ++experiment.undecodable;
        continue;
      }
      const auto& o = p.pose.orientation;
      const core::Timestamp t = ros2::from_ros_time(p.header.stamp);
      if (!truth.empty() && !(t > truth.back().time)) continue;  // pose_at wants strictly increasing stamps
      truth.push_back({t, {p.pose.position.x, p.pose.position.y, p.pose.position.z}, Eigen::Quaterniond(o.w, o.x, o.y, o.z).normalized()});
    }
  }
  if (truth.size() < 2) return core::InitError{core::ErrorCode::not_found, log.string() + ": fewer than two /truth/pose messages"};
  experiment.truth_poses = truth.size();
  experiment.flight_s = (truth.back().time - truth.front().time).to_seconds();
  for (std::size_t i = 1; i < truth.size(); ++i) experiment.path_m += (truth[i].p_world_body_m - truth[i - 1].p_world_body_m).norm();

  est::NominalState start;
  start.t = truth.front().time;
  start.p_world_body_m = truth.front().p_world_body_m;
  start.q_world_body = truth.front().q_world_body;
  start.v_world_body_m_s =
      (truth[1].p_world_body_m - truth[0].p_world_body_m) / std::max((truth[1].time - truth[0].time).to_seconds(), 1e-6);
  const MineSensorSet sets[] = {MineSensorSet::lidar, MineSensorSet::lidar_imu, MineSensorSet::lidar_imu_depth};
  std::vector<std::unique_ptr<LidarInertialNavigator>> navigators;
  for (const MineSensorSet set : sets) {
    LidarInertialConfig config;
    config.sensors = set;
    config.T_body_lidar = sim::T_body_sensor(rig.lidar);
    config.T_body_depth = sim::T_body_sensor(rig.depth);
    config.q_body_imu = rig.imu.q_body_sensor;
    STRATA_TRY(nav, LidarInertialNavigator::create(config, start));
    navigators.push_back(std::move(nav));
  }

  // Everything else in log order.
  reader.seek(core::Timestamp{0}, core::mcap::McapReader::kEndOfTime, ids);
  core::mcap::MessageView m;
  std::vector<float> ranges;
  std::vector<std::uint16_t> depth;
  DepthFrameView intrinsics;
  bool have_intrinsics = false;
  while (reader.next(m)) {
    const auto it = std::find_if(topic_of.begin(), topic_of.end(), [&](const auto& p) { return p.first == m.channel->id; });
    if (it == topic_of.end()) continue;
    scratch.reset();
    switch (it->second) {
      case Topic::imu: {
        ros2::Imu imu;
        if (!ros2::decode(m.data, imu, scratch).ok()) break;
        const core::Timestamp t = ros2::from_ros_time(imu.header.stamp);
        // One sensor per message: the other's covariance[0] is -1 (ROS's "not provided").
        if (imu.linear_acceleration_covariance[0] < 0.0) {
          const est::Vec3 w(imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z);
          for (auto& nav : navigators) nav->add_gyro(t, w);
        } else {
          const est::Vec3 f(imu.linear_acceleration.x, imu.linear_acceleration.y, imu.linear_acceleration.z);
          for (auto& nav : navigators) nav->add_accel(t, f);
        }
        continue;
      }
      case Topic::scan: {
        ros2::LaserScan scan;
        if (!ros2::decode(m.data, scan, scratch).ok()) break;
        ranges.assign(scan.ranges.begin(), scan.ranges.end());
        RevolutionView rev;
        rev.t0 = ros2::from_ros_time(scan.header.stamp);
        rev.angle_min_rad = static_cast<double>(scan.angle_min);
        rev.angle_increment_rad = static_cast<double>(scan.angle_increment);
        rev.time_increment_s = static_cast<double>(scan.time_increment);
        rev.ranges_m = ranges;
        for (auto& nav : navigators) nav->add_scan(rev);
        continue;
      }
      case Topic::camera_info: {
        ros2::CameraInfo info;
        if (!ros2::decode(m.data, info, scratch).ok()) break;
        intrinsics.width = static_cast<int>(info.width);
        intrinsics.height = static_cast<int>(info.height);
        intrinsics.fx = info.k[0];
        intrinsics.fy = info.k[4];
        intrinsics.cx = info.k[2];
        intrinsics.cy = info.k[5];
        have_intrinsics = true;
        continue;
      }
      case Topic::image: {
        ros2::Image image;
        if (!ros2::decode(m.data, image, scratch).ok()) break;
        const std::size_t row_bytes = std::size_t{2} * image.width;
        if (!have_intrinsics || image.encoding != "16UC1" || image.is_bigendian != 0 || image.width != static_cast<std::uint32_t>(intrinsics.width) ||
            image.height != static_cast<std::uint32_t>(intrinsics.height) || image.height == 0 || image.step < row_bytes ||
            image.data.size() < std::size_t{image.step} * (image.height - 1) + row_bytes) {
          continue;  // the first frame can precede its camera_info
        }
        depth.resize(std::size_t{image.width} * image.height);
        for (std::size_t v = 0; v < image.height; ++v) {
          std::memcpy(depth.data() + v * image.width, image.data.data() + v * image.step, row_bytes);
        }
        DepthFrameView frame = intrinsics;
        frame.depth_mm = depth;
        for (auto& nav : navigators) nav->add_depth(ros2::from_ros_time(image.header.stamp), frame);
        continue;
      }
      case Topic::truth: continue;
    }
    ++experiment.undecodable;
  }
  for (const auto& d : reader.damage()) experiment.damage.push_back(reader.describe(d));

  for (std::size_t k = 0; k < navigators.size(); ++k) {
    navigators[k]->finish();
    experiment.runs.push_back(score(sets[k], *navigators[k], truth));
    if (trajectories_dir.empty()) continue;
    std::string name = to_string(sets[k]);
    std::replace(name.begin(), name.end(), '+', '_');
    STRATA_CHECK(est::eval::write_tum((trajectories_dir / (name + ".tum")).string(), navigators[k]->estimates()));
  }
  return experiment;
}

}  // namespace strata::apps

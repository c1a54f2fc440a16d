// strata tum LOG --topic TOPIC [--out FILE]: writes a pose channel of a log (PoseStamped, e.g.
// /navigation/pose or /truth/pose) as a TUM trajectory, one line "t tx ty tz qx qy qz qw" per message,
// for `strata eval` and the TUM/evo tools. strata tum --freiburg-odom FILE [--laser-x M] [--out FILE]:
// the wheel odometry of a Freiburg benchmark log (t x y theta vx wz) as a TUM trajectory at its own
// stamps (the robot origin, or a laser M metres ahead of it), the baseline of `strata eval relations`
// (docs/freiburg-metric.md). Exit 0, 1 when the input cannot be read or has no poses, 2 on
// usage errors.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "commands.hpp"
#include "strata/core/cdr/ros2_codec.hpp"
#include "strata/core/mcap/reader.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/slam2d/freiburg_log.hpp"

namespace strata::cli {

namespace {
int usage(FILE* out) {
  std::fputs("usage: strata tum LOG --topic TOPIC [--out FILE]\n"
             "       strata tum --freiburg-odom FILE [--laser-x M] [--out FILE]\n"
             "Writes the geometry_msgs/msg/PoseStamped messages of TOPIC as a TUM trajectory (stdout by default),\n"
             "or the rows of a Freiburg benchmark odometry log (t x y theta vx wz) as planar poses at their stamps:\n"
             "the robot origin's, or with --laser-x those of a laser M metres ahead of it (FR079: 0.04).\n",
             out);
  return out == stdout ? 0 : 2;
}

int freiburg_odometry_to_tum(const std::string& odometry_path, double laser_x_m, const std::string& out_path) {
  namespace ev = estimator::eval;
  const auto log = estimator::slam2d::FreiburgOdometryLog::read(odometry_path);
  if (!log.ok()) {
    std::fprintf(stderr, "strata tum: %s\n", log.error().message.c_str());
    return 1;
  }
  ev::Trajectory trajectory;
  for (const auto& row : log.value().records()) {
    const estimator::slam2d::Pose2d T = row.T_odom_robot * estimator::slam2d::Pose2d{laser_x_m, 0.0, 0.0};
    trajectory.push_back(ev::StampedPose{row.time, estimator::Vec3(T.x_m, T.y_m, 0.0),
                                         estimator::Quat(Eigen::AngleAxisd(T.yaw_rad, estimator::Vec3::UnitZ()))});
  }
  if (out_path.empty()) {
    std::fputs(ev::format_tum(trajectory).c_str(), stdout);
  } else if (const auto written = ev::write_tum(out_path, trajectory); !written.ok()) {
    std::fprintf(stderr, "strata tum: %s\n", written.error().message.c_str());
    return 1;
  }
  std::fprintf(stderr, "strata tum: %zu poses (%zu duplicate rows dropped)\n", trajectory.size(),
               log.value().duplicates_dropped());
  return 0;
}
}  // namespace

int cmd_tum(int argc, char** argv) {
  std::string log, topic, out_path, freiburg_odometry;
  double laser_x_m = 0.0;
  bool laser_x_given = false;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") return usage(stdout);
    if (arg == "--laser-x" && i + 1 < argc) {
      char* end = nullptr;
      const char* value = argv[++i];
      laser_x_m = std::strtod(value, &end);
      if (end == value || *end != '\0' || !std::isfinite(laser_x_m) || std::fabs(laser_x_m) > 100.0) {
        std::fprintf(stderr, "strata tum: --laser-x must be a distance in metres (at most 100), got '%s'\n", value);
        return usage(stderr);
      }
      laser_x_given = true;
    } else if ((arg == "--topic" || arg == "--out" || arg == "--freiburg-odom") && i + 1 < argc) {
      (arg == "--topic" ? topic : arg == "--out" ? out_path : freiburg_odometry) = argv[++i];
    } else if (arg.rfind("--", 0) != 0 && log.empty()) {
      log = arg;
    } else {
      std::fprintf(stderr, "strata tum: unexpected argument '%s'\n", arg.c_str());
      return usage(stderr);
    }
  }
  if (!freiburg_odometry.empty()) {
    if (!log.empty() || !topic.empty()) return usage(stderr);
    return freiburg_odometry_to_tum(freiburg_odometry, laser_x_m, out_path);
  }
  if (log.empty() || topic.empty() || laser_x_given) return usage(stderr);
  auto reader = core::mcap::McapReader::open_file(log);
  if (!reader.ok()) {
    std::fprintf(stderr, "strata tum: %s\n", reader.error().message.c_str());
    return 1;
  }
  std::vector<std::uint16_t> ids;
  for (const auto& c : reader.value().channels()) {
    const auto* s = reader.value().schema(c.schema_id);
    if (c.topic == topic && s != nullptr && s->name == "geometry_msgs/msg/PoseStamped") ids.push_back(c.id);
  }
  if (ids.empty()) {
    std::fprintf(stderr, "strata tum: %s: no geometry_msgs/msg/PoseStamped channel %s\n", log.c_str(), topic.c_str());
    return 1;
  }
  FILE* out = out_path.empty() ? stdout : std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "strata tum: %s: cannot create\n", out_path.c_str());
    return 1;
  }
  reader.value().seek(core::Timestamp{0}, core::mcap::McapReader::kEndOfTime, ids);
  core::mcap::MessageView m;
  core::ros2::DecodeScratch scratch({});
  std::size_t written = 0, undecodable = 0;
  while (reader.value().next(m)) {
    core::ros2::PoseStamped p;
    if (!core::ros2::decode(m.data, p, scratch).ok()) {
      ++undecodable;
      continue;
    }
    const double t = core::ros2::from_ros_time(p.header.stamp).to_seconds();
    std::fprintf(out, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t, p.pose.position.x, p.pose.position.y,
                 p.pose.position.z, p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w);
    ++written;
  }
  if (out != stdout && std::fclose(out) != 0) {
    std::fprintf(stderr, "strata tum: %s: write failed\n", out_path.c_str());
    return 1;
  }
  for (const auto& d : reader.value().damage()) std::fprintf(stderr, "strata tum: %s\n", reader.value().describe(d).c_str());
  if (undecodable > 0) std::fprintf(stderr, "strata tum: %zu messages did not decode as PoseStamped\n", undecodable);
  std::fprintf(stderr, "strata tum: %zu poses\n", written);
  return written > 0 ? 0 : 1;
}

}  // namespace strata::cli

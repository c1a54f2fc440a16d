// strata slam2d: the planar lidar SLAM front-end and pose graph on a Freiburg-format scan and odometry
// log (../shared/data/freiburg2d/README.md), writing the optimised pose at every scan time as TUM.
// Exit code 0 on success, 1 when a file fails, 2 on usage errors.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include "commands.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/slam2d/freiburg_log.hpp"
#include "strata/estimator/slam2d/lidar_slam2d.hpp"
#include "strata/estimator/slam2d/occupancy_render.hpp"

namespace strata::cli {

namespace {

namespace s2 = estimator::slam2d;

int usage(FILE* out) {
  std::fputs(
      "usage: strata slam2d --scans FILE [--odom FILE] --out TRAJ.tum [--map OUT.pgm] [--laser X,Y,YAW]\n"
      "                     [--frame base|laser] [--angle-increment RAD] [--max-scans N] [--json FILE]\n"
      "Runs planar lidar SLAM (submaps, scan matching, loop closure, pose graph) on a Freiburg-format log\n"
      "and writes the optimised pose at every scan time in TUM format.\n"
      "  --odom FILE          wheel odometry (t x y theta vx wz) as the motion prior; without it the scan\n"
      "                       matcher starts each scan from the last pose\n"
      "  --laser X,Y,YAW      the laser's pose in the robot frame (m, m, rad; default 0,0,0)\n"
      "  --frame base|laser   which frame the trajectory gives (default base)\n"
      "  --angle-increment R  replaces the log's beam spacing (the export assumes pi/(n-1))\n"
      "  --map OUT.pgm        the occupancy grid at the optimised poses (5 cm cells, PGM)\n"
      "  --max-scans N        only the log's first N scans\n"
      "  --json FILE          counts, timing and real-time factor as JSON\n"
      "See docs/lidar-slam.md.\n",
      out);
  return out == stdout ? 0 : 2;
}

struct Args {
  std::string scans, odom, out, map, json;
  s2::Pose2d T_base_laser;
  bool laser_frame = false;
  std::optional<float> angle_increment_rad;
  std::size_t max_scans = 0;  // 0: all
};

bool parse_pose(const char* text, s2::Pose2d& pose) {
  double x = 0, y = 0, yaw = 0;
  char tail = 0;
  if (std::sscanf(text, "%lf,%lf,%lf%c", &x, &y, &yaw, &tail) != 3) return false;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) return false;
  pose = s2::Pose2d{x, y, yaw};
  return true;
}

std::string parse_args(int argc, char** argv, Args& a) {
  for (int i = 0; i < argc; ++i) {
    const std::string opt = argv[i];
    if (i + 1 >= argc) return opt + " needs a value";
    const char* value = argv[++i];
    if (opt == "--scans") a.scans = value;
    else if (opt == "--odom") a.odom = value;
    else if (opt == "--out") a.out = value;
    else if (opt == "--map") a.map = value;
    else if (opt == "--json") a.json = value;
    else if (opt == "--laser") {
      if (!parse_pose(value, a.T_base_laser)) return "--laser must be X,Y,YAW (three finite numbers)";
    } else if (opt == "--frame") {
      const std::string v = value;
      if (v != "base" && v != "laser") return "--frame must be base or laser, got '" + v + "'";
      a.laser_frame = v == "laser";
    } else if (opt == "--max-scans") {
      char* end = nullptr;
      const long long v = std::strtoll(value, &end, 10);
      if (end == value || *end != '\0' || v < 1) return "--max-scans must be a positive whole number";
      a.max_scans = static_cast<std::size_t>(v);
    } else if (opt == "--angle-increment") {
      char* end = nullptr;
      const double v = std::strtod(value, &end);
      if (end == value || *end != '\0' || !(v > 0.0) || v > 0.1) return "--angle-increment must be in (0, 0.1] rad";
      a.angle_increment_rad = static_cast<float>(v);
    } else {
      return "unknown option '" + opt + "'";
    }
  }
  if (a.scans.empty() || a.out.empty()) return "--scans and --out are required";
  return {};
}

bool write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(f);
}

}  // namespace

int cmd_slam2d(int argc, char** argv) {
  if (argc >= 1 && (std::string(argv[0]) == "--help" || std::string(argv[0]) == "-h")) return usage(stdout);
  Args a;
  if (const std::string error = parse_args(argc, argv, a); !error.empty()) {
    std::fprintf(stderr, "strata slam2d: %s\n", error.c_str());
    return usage(stderr);
  }
  s2::FreiburgScanOptions scan_options;
  scan_options.angle_increment_rad = a.angle_increment_rad;
  auto scans = s2::FreiburgScanLog::read(a.scans, scan_options);
  if (!scans.ok()) {
    std::fprintf(stderr, "strata slam2d: %s\n", scans.error().message.c_str());
    return 1;
  }
  std::optional<s2::FreiburgOdometryLog> odom;
  if (!a.odom.empty()) {
    auto read = s2::FreiburgOdometryLog::read(a.odom);
    if (!read.ok()) {
      std::fprintf(stderr, "strata slam2d: %s\n", read.error().message.c_str());
      return 1;
    }
    odom = std::move(read).value();
  }
  const s2::FreiburgScanLog& log = scans.value();
  const std::size_t scan_count = a.max_scans > 0 ? std::min(a.max_scans, log.size()) : log.size();

  s2::Slam2dConfig config;
  config.T_base_laser = a.T_base_laser;
  config.max_scans = static_cast<int>(scan_count);
  std::size_t most_beams = 1;
  for (std::size_t i = 0; i < scan_count; ++i) most_beams = std::max(most_beams, log.scan(i).ranges_m.size());
  config.max_points_per_scan = static_cast<int>(most_beams);
  config.max_nodes = static_cast<int>(scan_count);
  config.max_constraints = 8 * config.max_nodes + 20000;
  config.submaps.max_submaps = config.max_nodes / config.submaps.insertions_per_submap + 8;
  s2::LidarSlam2d slam;
  if (auto init = slam.init(config); !init.ok()) {
    std::fprintf(stderr, "strata slam2d: %s\n", init.error().message.c_str());
    return 1;
  }

  std::size_t without_odometry = 0;
  const auto started = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < scan_count; ++i) {
    std::optional<s2::Pose2d> T_odom_base;
    if (odom) {
      auto at = odom->odometry_at(log.time(i));
      if (at.ok()) T_odom_base = at.value();
      else ++without_odometry;
    }
    (void)slam.add_scan(log.scan(i), T_odom_base ? &*T_odom_base : nullptr);
  }
  slam.finish();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  estimator::eval::Trajectory trajectory;
  trajectory.reserve(static_cast<std::size_t>(slam.scan_count()));
  for (int i = 0; i < slam.scan_count(); ++i) {
    s2::Pose2d T = slam.scan_pose(i);
    if (a.laser_frame) T = T * a.T_base_laser;
    estimator::eval::StampedPose p;
    p.time = log.time(static_cast<std::size_t>(i));
    p.p_world_body_m = estimator::Vec3(T.x_m, T.y_m, 0.0);
    p.q_world_body = estimator::Quat(Eigen::AngleAxisd(T.yaw_rad, estimator::Vec3::UnitZ()));
    trajectory.push_back(p);
  }
  if (auto w = estimator::eval::write_tum(a.out, trajectory); !w.ok()) {
    std::fprintf(stderr, "strata slam2d: %s\n", w.error().message.c_str());
    return 1;
  }
  if (!a.map.empty()) {
    s2::OccupancyImage image;
    if (!s2::render_occupancy(slam, 0.05, 1.0, image) || !write_bytes(a.map, s2::encode_pgm(image))) {
      std::fprintf(stderr, "strata slam2d: map %s: could not be rendered or written\n", a.map.c_str());
      return 1;
    }
  }

  const s2::Slam2dCounters& c = slam.counters();
  const double span_s = scan_count > 1 ? (log.time(scan_count - 1) - log.time(0)).to_seconds() : 0.0;
  const double realtime = wall_s > 0.0 ? span_s / wall_s : 0.0;
  std::printf("scans %llu, nodes %llu, submaps %d, loop searches %llu, loop closures %llu, optimisations %llu\n",
              static_cast<unsigned long long>(c.scans), static_cast<unsigned long long>(c.nodes),
              slam.submaps().submap_count(), static_cast<unsigned long long>(c.loop_searches),
              static_cast<unsigned long long>(c.loop_closures), static_cast<unsigned long long>(c.optimisations));
  std::printf("readings: %llu no-return, %llu beyond max range, %llu non-finite; scans without odometry %zu\n",
              static_cast<unsigned long long>(c.no_return), static_cast<unsigned long long>(c.out_of_range),
              static_cast<unsigned long long>(c.non_finite), without_odometry);
  if (c.node_points_dropped > 0 || c.constraints_dropped > 0 || c.submaps_not_started > 0) {
    std::fprintf(stderr, "strata slam2d: warning: capacity reached: %llu node points, %llu constraints, %llu submaps dropped\n",
                 static_cast<unsigned long long>(c.node_points_dropped),
                 static_cast<unsigned long long>(c.constraints_dropped),
                 static_cast<unsigned long long>(c.submaps_not_started));
  }
  std::printf("%.1f s of data in %.2f s wall: %.1fx real time (one core)\n", span_s, wall_s, realtime);
  std::printf("wrote %s (%d poses)\n", a.out.c_str(), slam.scan_count());
  if (!a.json.empty()) {
    char text[768];
    std::snprintf(text, sizeof text,
                  "{\"scans\": %llu, \"nodes\": %llu, \"submaps\": %d, \"loop_searches\": %llu, "
                  "\"loop_closures\": %llu, \"optimisations\": %llu, \"constraints\": %d, "
                  "\"scans_without_odometry\": %zu, \"data_s\": %.3f, \"wall_s\": %.3f, \"realtime_factor\": %.2f}\n",
                  static_cast<unsigned long long>(c.scans), static_cast<unsigned long long>(c.nodes),
                  slam.submaps().submap_count(), static_cast<unsigned long long>(c.loop_searches),
                  static_cast<unsigned long long>(c.loop_closures), static_cast<unsigned long long>(c.optimisations),
                  slam.graph().constraint_count(), without_odometry, span_s, wall_s, realtime);
    std::ofstream f(a.json);
    f << text;
    if (!f) {
      std::fprintf(stderr, "strata slam2d: %s: could not be written\n", a.json.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace strata::cli

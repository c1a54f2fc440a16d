// strata vio --euroc DIR --out TRAJ.tum: the stereo + IMU front end on a EuRoC-format folder
// (docs/stereo.md). The IMU's still start gives the gravity-aligned attitude and the gyro bias; each
// stereo pair gives matches and landmarks, tracked from the previous pair with the gyro's rotation as
// the prior, and the RANSAC relative motion is composed into the trajectory. Output: T_world_body at
// every camera stamp in TUM format. The world frame is the reference's (--ref: its pose at the first
// camera stamp gives the position and yaw; roll and pitch are always the IMU's), else z up with yaw 0
// at the origin. Exit 0, 1 when the data or a file fails, 2 on usage errors.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "strata/apps/run_summary_json.hpp"
#include "strata/estimator/eval/tum_trajectory.hpp"
#include "strata/estimator/stereo/euroc_dataset.hpp"
#include "strata/estimator/stereo/static_initialisation.hpp"
#include "strata/estimator/stereo/stereo_frontend.hpp"

namespace strata::cli {

namespace {

namespace est = estimator;
namespace st = estimator::stereo;
using est::RigidTransform;

int usage(FILE* out) {
  std::fputs(
      "usage: strata vio --euroc DIR --out TRAJ.tum [--features sift|orb|akaze] [--max-features N]\n"
      "                  [--still-s S] [--ref REF.tum] [--ref-bias REF.csv] [--report FILE.json]\n"
      "Runs the stereo + IMU front end on a EuRoC folder (DIR holds mav0/) and writes T_world_body at each\n"
      "camera stamp.\n"
      "  --features      detector and descriptor (default sift; akaze stands in for the paper's SURF)\n"
      "  --max-features  per image (default 1000)\n"
      "  --still-s       the IMU is still for this long from the first image (default 4): attitude, gyro bias\n"
      "  --ref           a TUM reference: the world frame (its position and yaw at the first image) and the\n"
      "                  tilt error of the static initialisation\n"
      "  --ref-bias      a csv with the reference's gyro bias (OpenVINS's V1_01_easy.csv: time in ns, then\n"
      "                  p, q, v and bw in columns 12-14): the bias error at the first image\n"
      "  --report        per-frame figures and the initialisation as JSON\n"
      "See docs/stereo.md.\n",
      out);
  return out == stdout ? 0 : 2;
}

RigidTransform compose(const RigidTransform& a, const RigidTransform& b) {
  RigidTransform out;
  out.q = (a.q * b.q).normalized();
  out.t_m = a.q * b.t_m + a.t_m;
  return out;
}

RigidTransform inverse(const RigidTransform& T) {
  RigidTransform out;
  out.q = T.q.conjugate();
  out.t_m = -(out.q * T.t_m);
  return out;
}

// The body's rotation between two stamps from the bias-corrected gyro (rectangle rule at the IMU rate).
est::Quat gyro_rotation(const std::vector<est::ImuSample>& imu, std::size_t& cursor, core::Timestamp from,
                        core::Timestamp to, const est::Vec3& bias) {
  est::Quat q = est::Quat::Identity();
  while (cursor < imu.size() && imu[cursor].t <= from) ++cursor;
  core::Timestamp t = from;
  for (; cursor < imu.size() && imu[cursor].t <= to; ++cursor) {
    const double dt = (imu[cursor].t - t).to_seconds();
    q = (q * est::quat_exp((imu[cursor].gyro_imu_rad_s - bias) * dt)).normalized();
    t = imu[cursor].t;
  }
  return q;
}

// The gyro bias of the row nearest `t` (within 50 ms) of an OpenVINS ground-truth csv
// (#time(ns),px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz).
std::optional<est::Vec3> read_reference_bias(const std::string& path, core::Timestamp t, std::string& error) {
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) {
    error = path + ": cannot open";
    return std::nullopt;
  }
  char line[1024];
  std::optional<est::Vec3> best;
  long long best_dt = 50'000'000;
  int line_number = 0;
  while (std::fgets(line, sizeof line, f)) {
    ++line_number;
    if (line[0] == '#' || line[0] == '\n') continue;
    long long ns = 0;
    double v[13];
    if (std::sscanf(line, "%lld,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &ns, &v[0], &v[1], &v[2], &v[3], &v[4],
                    &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11], &v[12]) != 14) {
      error = path + ": line " + std::to_string(line_number) + ": expected time in ns and at least 13 numbers";
      std::fclose(f);
      return std::nullopt;
    }
    if (std::llabs(ns - t.ns) <= best_dt) {
      best_dt = std::llabs(ns - t.ns);
      best = est::Vec3(v[10], v[11], v[12]);
    }
  }
  std::fclose(f);
  if (!best) error = path + ": no row within 50 ms of the first image";
  return best;
}

struct FrameRow {
  st::StereoFrameReport report;
  double elapsed_ms = 0.0;
};

double deg(double rad) { return rad * 180.0 / M_PI; }

std::string vec_json(const est::Vec3& v) {
  std::string out = "[";
  for (int i = 0; i < 3; ++i) {
    char text[40];
    std::snprintf(text, sizeof text, "%.9g", v[i]);
    out += text;
    if (i < 2) out += ", ";
  }
  return out + "]";
}

bool write_report(const std::string& path, const std::string& dir, st::FeatureKind features,
                  const st::EurocDataset& data, const st::StaticInitialisation& init, const est::eval::StampedPose* ref0,
                  const std::optional<est::Vec3>& ref_bias, const std::vector<FrameRow>& rows,
                  std::size_t skipped_frames) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "{\"euroc\": %s, \"features\": \"%s\", \"frames_listed\": %zu, \"frames_skipped\": %zu,\n",
               apps::json_quote(dir).c_str(), st::to_string(features), data.frames.size(), skipped_frames);
  std::fprintf(f, " \"bad_csv_lines\": %llu, \"rows_without_png\": %llu, \"rows_without_partner\": %llu,\n",
               static_cast<unsigned long long>(data.bad_csv_lines), static_cast<unsigned long long>(data.rows_without_png),
               static_cast<unsigned long long>(data.rows_without_partner));
  std::fprintf(f,
               " \"static_init\": {\"samples\": %llu, \"still_s\": %.6f, \"roll_deg\": %.6f, \"pitch_deg\": %.6f, "
               "\"yaw_deg\": %.6f, \"gyro_bias_rad_s\": %s, \"mean_specific_force_m_s2\": %s",
               static_cast<unsigned long long>(init.samples), init.still_s, deg(init.roll_rad), deg(init.pitch_rad),
               deg(init.yaw_rad), vec_json(init.gyro_bias_rad_s).c_str(), vec_json(init.mean_specific_force_m_s2).c_str());
  if (ref0) {
    std::fprintf(f, ", \"tilt_error_deg\": %.6f, \"attitude_error_deg\": %.6f",
                 deg(st::tilt_error_rad(init.q_world_body, ref0->q_world_body)),
                 deg(est::angle_between_rad(init.q_world_body, ref0->q_world_body)));
  }
  if (ref_bias) {
    std::fprintf(f, ", \"gyro_bias_error_rad_s\": %s", vec_json(init.gyro_bias_rad_s - *ref_bias).c_str());
  }
  std::fputs("},\n \"frames\": [", f);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const st::StereoFrameReport& r = rows[i].report;
    std::fprintf(f,
                 "%s\n  {\"t_ns\": %lld, \"features_left\": %zu, \"features_right\": %zu, \"stereo_matches\": %zu, "
                 "\"reprojection_mean_px\": %.6f, \"reprojection_rmse_px\": %.6f, \"tracked\": %zu, \"inliers\": %zu, "
                 "\"motion_valid\": %s, \"translation_m\": %.6f, \"rotation_deg\": %.6f, \"inlier_error_px\": %.6f}",
                 i ? "," : "", static_cast<long long>(r.t.ns), r.features_left, r.features_right, r.stereo.matches,
                 r.stereo.reprojection_mean_px, r.stereo.reprojection_rmse_px, r.motion.tracked, r.motion.inliers,
                 r.motion.valid ? "true" : "false", r.motion.T_prev_curr.t_m.norm(),
                 deg(est::quat_log(r.motion.T_prev_curr.q).norm()), r.motion.inlier_mean_error_px);
  }
  std::fputs("\n ]}\n", f);
  return std::fclose(f) == 0;
}

}  // namespace

int cmd_vio(int argc, char** argv) {
  std::string dir, out_path, report_path, ref_path, ref_bias_path;
  st::StereoFrontendConfig config;
  double still_s = 4.0;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") return usage(stdout);
    if (i + 1 >= argc) {
      std::fprintf(stderr, "strata vio: %s needs a value\n", arg.c_str());
      return usage(stderr);
    }
    const std::string value = argv[++i];
    char* end = nullptr;
    if (arg == "--euroc") dir = value;
    else if (arg == "--out") out_path = value;
    else if (arg == "--report") report_path = value;
    else if (arg == "--ref") ref_path = value;
    else if (arg == "--ref-bias") ref_bias_path = value;
    else if (arg == "--features") {
      if (!st::parse_feature_kind(value, config.features)) {
        std::fprintf(stderr, "strata vio: --features must be sift, orb or akaze, got '%s'\n", value.c_str());
        return 2;
      }
    } else if (arg == "--max-features") {
      const long n = std::strtol(value.c_str(), &end, 10);
      if (end == value.c_str() || *end != '\0' || n < 3 || n > 100000) {
        std::fprintf(stderr, "strata vio: --max-features must be a whole number from 3 to 100000\n");
        return 2;
      }
      config.max_features = static_cast<std::size_t>(n);
    } else if (arg == "--still-s") {
      still_s = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || !(still_s > 0.0) || still_s > 3600.0) {
        std::fprintf(stderr, "strata vio: --still-s must be a positive number of seconds (at most 3600)\n");
        return 2;
      }
    } else {
      std::fprintf(stderr, "strata vio: unknown option '%s'\n", arg.c_str());
      return usage(stderr);
    }
  }
  if (dir.empty() || out_path.empty()) return usage(stderr);
  if (!st::stereo_frontend_available()) {
    std::fprintf(stderr, "strata vio: this strata was built without OpenCV, so it has no stereo front end\n");
    return 1;
  }

  auto dataset = st::read_euroc(dir);
  if (!dataset.ok()) {
    std::fprintf(stderr, "strata vio: %s\n", dataset.error().message.c_str());
    return 1;
  }
  const st::EurocDataset& data = dataset.value();
  for (const std::string& w : data.warnings) std::fprintf(stderr, "strata vio: warning: %s\n", w.c_str());

  const core::Timestamp t0 = data.frames.front().t;
  std::optional<est::eval::StampedPose> ref0;
  if (!ref_path.empty()) {
    auto ref = est::eval::read_tum(ref_path);
    if (!ref.ok()) {
      std::fprintf(stderr, "strata vio: %s\n", ref.error().message.c_str());
      return 1;
    }
    const est::eval::StampedPose* nearest = nullptr;
    for (const auto& p : ref.value()) {
      if (!nearest || std::llabs((p.time - t0).ns) < std::llabs((nearest->time - t0).ns)) nearest = &p;
    }
    if (!nearest || std::llabs((nearest->time - t0).ns) > 50'000'000) {
      std::fprintf(stderr, "strata vio: %s: no pose within 50 ms of the first image (%.9f s)\n", ref_path.c_str(), t0.to_seconds());
      return 1;
    }
    ref0 = *nearest;
  }

  std::optional<est::Vec3> ref_bias;
  if (!ref_bias_path.empty()) {
    std::string error;
    ref_bias = read_reference_bias(ref_bias_path, t0, error);
    if (!ref_bias) {
      std::fprintf(stderr, "strata vio: %s\n", error.c_str());
      return 1;
    }
  }

  // Static initialisation over the still start, motors idling as in EuRoC.
  const est::GyroRestCalibrationConfig rest = st::idling_rest_config(data.imu.noise, data.imu.rate_hz);
  const double yaw_rad = ref0 ? est::euler_zyx_from_quat(ref0->q_world_body).z() : 0.0;
  auto initialised = st::initialise_static(data.imu.samples, t0, t0 + core::Duration::from_seconds(still_s), yaw_rad, rest);
  if (!initialised.ok()) {
    std::fprintf(stderr, "strata vio: %s\n", initialised.error().message.c_str());
    return 1;
  }
  const st::StaticInitialisation& init = initialised.value();
  std::printf("static init: %llu IMU samples over %.2f s still: roll %.3f deg, pitch %.3f deg, yaw %.3f deg (%s)\n",
              static_cast<unsigned long long>(init.samples), init.still_s, deg(init.roll_rad), deg(init.pitch_rad),
              deg(init.yaw_rad), ref0 ? "the reference's" : "zero");
  std::printf("static init: gyro bias (%.6f, %.6f, %.6f) rad/s\n", init.gyro_bias_rad_s.x(), init.gyro_bias_rad_s.y(),
              init.gyro_bias_rad_s.z());
  if (ref_bias) {
    const est::Vec3 e = init.gyro_bias_rad_s - *ref_bias;
    std::printf("static init: gyro bias error (%.6f, %.6f, %.6f) rad/s against %s\n", e.x(), e.y(), e.z(),
                ref_bias_path.c_str());
  }
  if (ref0) {
    std::printf("static init: tilt error %.3f deg, attitude error %.3f deg against %s at %.6f s\n",
                deg(st::tilt_error_rad(init.q_world_body, ref0->q_world_body)),
                deg(est::angle_between_rad(init.q_world_body, ref0->q_world_body)), ref_path.c_str(),
                ref0->time.to_seconds());
  }

  auto created = st::create_stereo_frontend(data.rig, config);
  if (!created.ok()) {
    std::fprintf(stderr, "strata vio: %s\n", created.error().message.c_str());
    return 1;
  }
  st::StereoFrontend& frontend = *created.value();
  const RigidTransform T_body_rect = frontend.rectified().T_body_rect0;
  const RigidTransform T_rect_body = inverse(T_body_rect);

  RigidTransform T_world_body0;
  T_world_body0.q = init.q_world_body;
  if (ref0) T_world_body0.t_m = ref0->p_world_body_m;
  RigidTransform T_world_rect = compose(T_world_body0, T_body_rect);

  est::eval::Trajectory trajectory;
  std::vector<FrameRow> rows;
  std::size_t skipped = 0, cursor = 0, without_motion = 0;
  core::Timestamp previous_t;
  bool have_previous = false;
  for (const st::EurocStereoFrame& frame : data.frames) {
    RigidTransform prior;
    if (have_previous) {
      const est::Quat q_body = gyro_rotation(data.imu.samples, cursor, previous_t, frame.t, init.gyro_bias_rad_s);
      prior.q = (T_rect_body.q * q_body * T_body_rect.q).normalized();
    }
    const auto start = std::chrono::steady_clock::now();
    auto processed = frontend.process_files(frame.t, frame.left_png, frame.right_png, prior);
    const double elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!processed.ok()) {
      ++skipped;
      std::fprintf(stderr, "strata vio: %s; frame skipped\n", processed.error().message.c_str());
      continue;
    }
    const st::StereoFrameReport& r = processed.value();
    if (r.has_previous) {
      if (r.motion.valid) {
        T_world_rect = compose(T_world_rect, r.motion.T_prev_curr);
      } else {
        ++without_motion;
        T_world_rect = compose(T_world_rect, prior);  // the gyro's rotation only
      }
    }
    const RigidTransform T_world_body = compose(T_world_rect, T_rect_body);
    trajectory.push_back(est::eval::StampedPose{frame.t, T_world_body.t_m, T_world_body.q});
    rows.push_back(FrameRow{r, elapsed_ms});
    previous_t = frame.t;
    have_previous = true;
  }
  if (rows.empty()) {
    std::fprintf(stderr, "strata vio: no stereo pair could be processed\n");
    return 1;
  }

  // Summary over the processed frames.
  double matches = 0, reprojection_sq = 0, observations = 0, tracked = 0, inliers = 0, ms = 0, max_t = 0, max_r = 0;
  std::size_t min_matches = rows.front().report.stereo.matches, moving = 0;
  for (const FrameRow& row : rows) {
    const st::StereoFrameReport& r = row.report;
    matches += static_cast<double>(r.stereo.matches);
    min_matches = std::min(min_matches, r.stereo.matches);
    const double n = 2.0 * static_cast<double>(r.stereo.matches);
    reprojection_sq += r.stereo.reprojection_rmse_px * r.stereo.reprojection_rmse_px * n;
    observations += n;
    ms += row.elapsed_ms;
    if (!r.has_previous) continue;
    ++moving;
    tracked += static_cast<double>(r.motion.tracked);
    inliers += static_cast<double>(r.motion.inliers);
    if (r.motion.valid) {
      max_t = std::max(max_t, r.motion.T_prev_curr.t_m.norm());
      max_r = std::max(max_r, deg(est::quat_log(r.motion.T_prev_curr.q).norm()));
    }
  }
  const double frames = static_cast<double>(rows.size());
  const double pairs = std::max(1.0, static_cast<double>(moving));
  std::printf("frames: %zu processed, %zu skipped (%s, max %zu features per image)\n", rows.size(), skipped,
              st::to_string(config.features), config.max_features);
  std::printf("stereo: %.1f matches per frame (min %zu), reprojection rmse %.3f px over both raw images\n",
              matches / frames, min_matches, observations > 0 ? std::sqrt(reprojection_sq / observations) : 0.0);
  std::printf("tracking: %.1f tracked and %.1f RANSAC inliers per frame pair, %zu pairs without a motion\n", tracked / pairs,
              inliers / pairs, without_motion);
  std::printf("motion: largest frame-to-frame translation %.4f m, rotation %.4f deg\n", max_t, max_r);
  std::printf("time: %.1f ms per stereo frame (camera period %.1f ms)\n", ms / frames, 1000.0 / data.camera_rate_hz);

  const auto written = est::eval::write_tum(out_path, trajectory);
  if (!written.ok()) {
    std::fprintf(stderr, "strata vio: %s\n", written.error().message.c_str());
    return 1;
  }
  if (!report_path.empty() &&
      !write_report(report_path, dir, config.features, data, init, ref0 ? &*ref0 : nullptr, ref_bias, rows, skipped)) {
    std::fprintf(stderr, "strata vio: %s: cannot write the report\n", report_path.c_str());
    return 1;
  }
  return 0;
}

}  // namespace strata::cli

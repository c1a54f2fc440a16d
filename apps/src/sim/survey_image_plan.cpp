// The frames of a simulated survey image folder and its truth file (apps/sim_survey_images.hpp):
// pure computation, built everywhere.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <fstream>

#include "strata/apps/map_evaluation.hpp"
#include "strata/apps/sim_survey_images.hpp"

namespace strata::apps {

namespace {

namespace geo = estimator::geo;

constexpr double kRadToDeg = 57.295779513082320876798;

// A stream of the run's seed of its own, so the GNSS error does not repeat the world's draws.
constexpr std::uint64_t kGnssStream = 0x474E5353'5441474Bull;  // "GNSSTAGK"

// senseFly's airframe attitude: roll, pitch and heading (Z-Y-X) of the body FRD in NED.
void airframe_attitude(const Eigen::Quaterniond& q_world_body, SimSurveyFrame& f) {
  const Eigen::Matrix3d R_ned_enu = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  const Eigen::Matrix3d R_flu_frd = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  const Eigen::Matrix3d R = R_ned_enu * q_world_body.toRotationMatrix() * R_flu_frd;
  f.roll_deg = std::atan2(R(2, 1), R(2, 2)) * kRadToDeg;
  f.pitch_deg = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * kRadToDeg;
  f.heading_deg = std::atan2(R(1, 0), R(0, 0)) * kRadToDeg;
  if (f.heading_deg < 0.0) f.heading_deg += 360.0;
}

const char* quality_name(sim::GnssQuality q) { return q == sim::GnssQuality::rtk_fixed ? "rtk_fixed" : "standard"; }

}  // namespace

sim::WorldCameraConfig sim_survey_camera(const SimScenario& scenario) {
  sim::WorldCameraConfig c;
  c.scene = scenario.scene();
  // The defaults: OpenREALM's intrinsics, no gimbal (fixed_attitude: nadir, image x along the body's
  // right, so across the track), the optical centre at the body origin.
  return c;
}

core::InitResult<std::vector<SimSurveyFrame>> plan_sim_survey_frames(const SimScenario& scenario,
                                                                      const sim::WorldCameraConfig& camera,
                                                                      const SimSurveyImagesOptions& options) {
  const std::vector<sim::SurveyPhoto>& photos = scenario.survey_photos();
  if (photos.empty()) {
    return core::InitError{core::ErrorCode::config_error, "sim images: flight '" + scenario.flight_name() + "' of world " +
                                                              scenario.world_name() + " plans no photos (a survey flight does)"};
  }
  if (!(options.gnss_rate_hz > 0.0) || !std::isfinite(options.gnss_rate_hz)) {
    return core::InitError{core::ErrorCode::config_error, "sim images: gnss_rate_hz must be positive"};
  }
  STRATA_TRY(enu, geo::LocalGeodeticFrame::create({kSimWorldOrigin.latitude_deg, kSimWorldOrigin.longitude_deg, kSimWorldOrigin.height_m}));
  const std::size_t count = options.max_frames == 0 ? photos.size() : std::min(options.max_frames, photos.size());
  // Only the trajectory's pose is needed: a camera without its ray table.
  sim::WorldCameraConfig pose_only = camera;
  pose_only.intrinsics.width_px = pose_only.intrinsics.height_px = 0;
  const sim::WorldCamera pose_camera(pose_only, nullptr);

  core::Rng rng(options.seed ^ kGnssStream);
  sim::GnssPositionError error(sim::gnss_error_model(options.gnss));
  const double epoch_s = 1.0 / options.gnss_rate_hz;
  std::int64_t epochs = 0;  // steps taken; epoch k (at k * epoch_s) is the (k + 1)-th
  std::vector<SimSurveyFrame> frames;
  frames.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    SimSurveyFrame f;
    char name[32];
    std::snprintf(name, sizeof name, "IMG_%04zu.jpg", i + 1);
    f.file = name;
    // Tags carry milliseconds: the frame is taken at its tagged time.
    f.t_s = std::round(photos[i].t_s * 1000.0) / 1000.0;
    const core::Timestamp t = core::Timestamp::from_seconds(f.t_s);
    f.T_world_camera = pose_camera.T_world_camera(t);
    airframe_attitude(scenario.trajectory().at(f.t_s).q_world_body, f);
    const auto last_epoch = static_cast<std::int64_t>(std::floor(f.t_s / epoch_s + 1e-9));
    while (epochs <= last_epoch) {
      error.step(epoch_s, rng);
      ++epochs;
    }
    f.gnss_error_enu_m = error.enu_m();
    const Eigen::Vector3d p_m = f.T_world_camera.translation();
    const auto truth = enu.enu_to_wgs84(p_m);
    const auto tagged = enu.enu_to_wgs84(p_m + f.gnss_error_enu_m);
    if (!truth.ok() || !tagged.ok()) {
      return core::InitError{core::ErrorCode::invalid_argument, "sim images: " + f.file + ": the camera position has no WGS84 coordinates"};
    }
    f.truth = truth.value();
    f.tagged = tagged.value();
    frames.push_back(f);
  }
  return frames;
}

core::InitStatus write_sim_survey_truth(const std::filesystem::path& path, const SimScenario& scenario,
                                        const sim::WorldCameraConfig& camera, const SimSurveyImagesOptions& options,
                                        const std::vector<SimSurveyFrame>& frames) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream out(path);
  if (!out) return core::InitError{core::ErrorCode::io_error, path.string() + ": cannot create"};
  const sim::WorldCameraIntrinsics& k = camera.intrinsics;
  const sim::GnssErrorModel& model = sim::gnss_error_model(options.gnss);
  char line[640];
  std::snprintf(line, sizeof line,
                "# strata sim %s --flight %s --seed %" PRIu64 ": the true cameras of the %zu images of this folder\n"
                "# world frame: local ENU at %.7f, %.7f, %.3f m (WGS84, ellipsoidal height); heights and tags ellipsoidal\n"
                "# camera: optical frame (x right, y down, z forward); %dx%d px, fx %.3f fy %.3f cx %.3f cy %.3f, k1 %g k2 %g p1 %g p2 %g k3 %g\n"
                "# gnss: %s (%.2f m per horizontal axis, %.2f m vertical, Gauss-Markov %.0f s, epochs at %.1f Hz)\n",
                scenario.world_name().c_str(), scenario.flight_name().c_str(), options.seed, frames.size(),
                kSimWorldOrigin.latitude_deg, kSimWorldOrigin.longitude_deg, kSimWorldOrigin.height_m, k.width_px, k.height_px,
                k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3, quality_name(options.gnss), model.sigma_h_m, model.sigma_v_m,
                model.correlation_s, options.gnss_rate_hz);
  out << line
      << "file,t_s,utc_s,x_m,y_m,z_m,qw,qx,qy,qz,latitude_deg,longitude_deg,height_m,tag_latitude_deg,tag_longitude_deg,"
         "tag_height_m,error_east_m,error_north_m,error_up_m,roll_deg,pitch_deg,heading_deg\n";
  for (const SimSurveyFrame& f : frames) {
    const Eigen::Vector3d p = f.T_world_camera.translation();
    const Eigen::Quaterniond q(f.T_world_camera.linear());
    std::snprintf(line, sizeof line,
                  "%s,%.3f,%.3f,%.4f,%.4f,%.4f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.4f,%.9f,%.9f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                  f.file.c_str(), f.t_s, static_cast<double>(kSimUtcAtZero_s) + f.t_s, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(),
                  q.z(), f.truth.latitude_deg, f.truth.longitude_deg, f.truth.height_m, f.tagged.latitude_deg,
                  f.tagged.longitude_deg, f.tagged.height_m, f.gnss_error_enu_m.x(), f.gnss_error_enu_m.y(),
                  f.gnss_error_enu_m.z(), f.roll_deg, f.pitch_deg, f.heading_deg);
    out << line;
  }
  out.close();
  if (!out) return core::InitError{core::ErrorCode::io_error, path.string() + ": write failed"};
  return core::Ok{};
}

}  // namespace strata::apps

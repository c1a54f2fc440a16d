// The survey's structure from motion (built where OpenCV and Ceres are found; docs/survey.md).
#include "strata/estimator/survey/incremental_reconstruction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include <opencv2/calib3d.hpp>

#include "bundle_adjustment.hpp"
#include "survey_features.hpp"
#include "triangulation.hpp"

namespace strata::estimator::survey {
namespace {

struct Observation {
  int frame = -1;
  int feature = -1;
};

struct Track {
  std::vector<Observation> observations;
  int point = -1;  // index into the points, -1 while not triangulated
};

struct Frame {
  std::size_t input_index = 0;
  FrameFeatures features;
  std::vector<int> track_of;  // per feature, -1 when in no track
  Eigen::Vector3d gnss_enu_m = Eigen::Vector3d::Zero();
  bool has_gnss = false;
};

struct PairLink {
  int frame = -1;
  PairVerification verification;  // a = the new frame, b = `frame`
};

// The first camera of a survey: looking straight down, turned so that the verified motion to the
// second frame (in the first camera's coordinates) points along the GNSS track (east without GNSS).
Eigen::Matrix3d bootstrap_R_world_camera(const Eigen::Vector3d& motion_camera, const Eigen::Vector3d& track_world) {
  const Eigen::Vector3d a1 = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d a2 = motion_camera - motion_camera.dot(a1) * a1;
  const Eigen::Vector3d b1 = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d b2(track_world.x(), track_world.y(), 0.0);
  if (a2.norm() < 1e-9) a2 = Eigen::Vector3d::UnitX();
  if (b2.norm() < 1e-9) b2 = Eigen::Vector3d::UnitX();
  a2.normalize();
  b2.normalize();
  Eigen::Matrix3d A, B;
  A << a1, a2, a1.cross(a2);
  B << b1, b2, b1.cross(b2);
  return B * A.transpose();
}

class Reconstruction final : public IncrementalReconstruction {
 public:
  explicit Reconstruction(const ReconstructionConfig& config)
      : config_(config), detector_(config.features, config.max_features) {}

  PlacementResult add_frame(const FrameInput& input) override {
    PlacementResult result;
    const std::size_t input_index = inputs_++;
    if (input.grey == nullptr || input.grey->empty() || input.grey->channels != 1 || !input.camera.valid()) {
      result.placement = FramePlacement::no_features;
      result.message = "no grey image or no camera";
      return result;
    }
    if (frames_.size() >= config_.max_frames) {
      result.placement = FramePlacement::capacity;
      result.message = "the survey holds max_frames=" + std::to_string(config_.max_frames) + " frames already";
      return result;
    }
    if (!camera_set_) {
      camera_ = {input.camera.f_px, input.camera.k1, input.camera.k2};
      nominal_ = input.camera;
      camera_set_ = true;
    } else if (input.camera.width_px != nominal_.width_px || input.camera.height_px != nominal_.height_px) {
      result.placement = FramePlacement::no_features;
      result.message = "image is " + std::to_string(input.camera.width_px) + "x" + std::to_string(input.camera.height_px) +
                       ", the survey's camera " + std::to_string(nominal_.width_px) + "x" + std::to_string(nominal_.height_px);
      return result;
    }

    Frame frame;
    frame.input_index = input_index;
    frame.gnss_enu_m = input.gnss_enu_m;
    frame.has_gnss = input.has_gnss;
    detector_.detect(*input.grey, camera(), frame.features);
    frame.track_of.assign(frame.features.px.size(), -1);
    result.features = frame.features.px.size();
    if (result.features < config_.min_inliers) {
      result.placement = FramePlacement::no_features;
      result.message = std::to_string(result.features) + " features, fewer than min_inliers=" + std::to_string(config_.min_inliers);
      return result;
    }

    std::vector<PairLink> links = verified_links(frame, result);
    if (frames_.empty() || points_.empty()) {
      if (!frames_.empty() && !links.empty() && bootstrap(frame, links.front(), result)) return result;
      // Nothing to place against yet (or the first frame matched nothing): this one starts the map,
      // and the previous first frame waits with the other unplaced ones.
      const bool restarted = !frames_.empty();
      if (restarted) keep_pending(std::move(frames_.front()));
      frames_.clear();
      poses_.clear();
      tracks_.clear();
      frames_.push_back(std::move(frame));
      poses_.push_back({});
      result.placement = FramePlacement::first_frame;
      if (restarted) result.message = "the previous first frame matched nothing; the map starts again here";
      return result;
    }
    if (links.empty()) {
      result.placement = FramePlacement::no_match;
      result.message = "no placed frame verified a match (" + std::to_string(result.pairs_tried) + " tried); kept to retry";
      keep_pending(std::move(frame));
      return result;
    }
    if (!place(frame, links, result)) {
      keep_pending(std::move(frame));
      return result;
    }
    add_placed(std::move(frame), links, result);
    result.late_placed = retry_pending();
    result.georeference_refit = maybe_georeference();
    return result;
  }

  FinishReport finish() override {
    FinishReport report;
    if (points_.empty()) return report;
    BaSummary summary;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<bool> variable(frames_.size(), true);
      if (!gnss_priors_active()) variable[0] = false;  // the visual-only block is held by its first frame
      summary = run_bundle(variable, config_.self_calibrate, pass == 0 ? 50 : 20);
      if (pass == 0) report.initial_rms_px = summary.initial_rms_px;
      remove_outliers(variable);
    }
    report.iterations = summary.iterations;
    report.frames_placed = frames_.size();
    report.camera = camera();
    double sum2 = 0.0;
    std::size_t n = 0;
    for (const Track& t : tracks_) {
      if (t.point < 0) continue;
      ++report.points;
      for (const Observation& o : t.observations) {
        Eigen::Vector2d px;
        if (!reproject(poses_[static_cast<std::size_t>(o.frame)], camera_, nominal_.cx_px, nominal_.cy_px, point(t.point), px)) continue;
        sum2 += (px - frames_[static_cast<std::size_t>(o.frame)].features.px[static_cast<std::size_t>(o.feature)]).squaredNorm();
        ++n;
      }
    }
    report.observations = n;
    report.reprojection_rms_px = n == 0 ? 0.0 : std::sqrt(sum2 / static_cast<double>(n));
    double h2 = 0.0, v2 = 0.0;
    std::size_t g = 0;
    std::vector<Eigen::Vector3d> centres, gnss;
    for (std::size_t f = 0; f < frames_.size(); ++f) {
      if (!frames_[f].has_gnss) continue;
      const Eigen::Vector3d r = centre(f) - frames_[f].gnss_enu_m;
      h2 += r.head<2>().squaredNorm();
      v2 += r.z() * r.z();
      report.gnss_max_horizontal_m = std::max(report.gnss_max_horizontal_m, r.head<2>().norm());
      centres.push_back(centre(f));
      gnss.push_back(frames_[f].gnss_enu_m);
      ++g;
    }
    if (g > 0) {
      report.gnss_rms_horizontal_m = std::sqrt(h2 / static_cast<double>(g));
      report.gnss_rms_vertical_m = std::sqrt(v2 / static_cast<double>(g));
    }
    report.georeference = fit_georeference_robust(centres, gnss, config_.georeference_min_spread_m);
    return report;
  }

  std::vector<PlacedFrame> placed_frames() const override {
    std::vector<PlacedFrame> out;
    if (points_.empty()) return out;  // a lone first frame is not placed yet
    for (std::size_t f = 0; f < frames_.size(); ++f) {
      PlacedFrame p;
      p.input_index = frames_[f].input_index;
      p.T_world_camera.linear() = R_camera_world(f).transpose();
      p.T_world_camera.translation() = centre(f);
      p.gnss_enu_m = frames_[f].gnss_enu_m;
      p.has_gnss = frames_[f].has_gnss;
      out.push_back(p);
    }
    return out;
  }

  SurveyCamera camera() const override {
    SurveyCamera c = nominal_;
    c.f_px = camera_[0];
    c.k1 = camera_[1];
    c.k2 = camera_[2];
    return c;
  }

  std::vector<TiePoint> tie_points(std::size_t input_index) const override {
    std::vector<TiePoint> out;
    for (const Frame& frame : frames_) {
      if (frame.input_index != input_index) continue;
      for (std::size_t i = 0; i < frame.track_of.size(); ++i) {
        const int t = frame.track_of[i];
        if (t < 0 || tracks_[static_cast<std::size_t>(t)].point < 0) continue;
        out.push_back({frame.features.px[i], point(tracks_[static_cast<std::size_t>(t)].point)});
      }
    }
    return out;
  }

  std::vector<Eigen::Vector3d> points() const override {
    std::vector<Eigen::Vector3d> out;
    for (const Track& t : tracks_) {
      if (t.point >= 0) out.push_back(point(t.point));
    }
    return out;
  }

 private:
  // --- poses and points -------------------------------------------------------------------------
  Eigen::Matrix3d R_camera_world(std::size_t f) const {
    const auto& p = poses_[f];
    const Eigen::Vector3d w(p[0], p[1], p[2]);
    const double angle = w.norm();
    if (angle < 1e-15) return Eigen::Matrix3d::Identity();
    return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  }
  Eigen::Vector3d centre(std::size_t f) const { return {poses_[f][3], poses_[f][4], poses_[f][5]}; }
  CameraPose camera_pose(std::size_t f) const { return {R_camera_world(f), centre(f)}; }
  void set_pose(std::size_t f, const Eigen::Matrix3d& R_cw, const Eigen::Vector3d& c) {
    const Eigen::AngleAxisd aa(R_cw);
    const Eigen::Vector3d w = aa.angle() * aa.axis();
    poses_[f] = {w.x(), w.y(), w.z(), c.x(), c.y(), c.z()};
  }
  Eigen::Vector3d point(int p) const {
    const auto& x = points_[static_cast<std::size_t>(p)];
    return {x[0], x[1], x[2]};
  }
  double reprojection_px(std::size_t f, const Eigen::Vector3d& p_world, const Eigen::Vector2d& px) const {
    Eigen::Vector2d predicted;
    if (!reproject(poses_[f], camera_, nominal_.cx_px, nominal_.cy_px, p_world, predicted)) return std::numeric_limits<double>::infinity();
    return (predicted - px).norm();
  }
  // Two frames farther apart than this cannot overlap: the configured distance, or with 0 one and a half
  // footprint widths at the median height above the ground (until that is known, 120 m).
  double max_pair_distance_m() const {
    if (config_.max_pair_distance_m > 0.0) return config_.max_pair_distance_m;
    if (!ground_known_ || frames_.empty()) return 120.0;
    std::vector<double> heights;
    for (std::size_t f = 0; f < frames_.size(); ++f) heights.push_back(centre(f).z() - ground_z_m_);
    std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2), heights.end());
    const double width_m = std::max(1.0, heights[heights.size() / 2]) * nominal_.width_px / camera_[0];
    return 1.5 * width_m;
  }

  bool gnss_priors_active() const { return config_.georeference == GeoreferenceMode::refined || !georeference_fixed_; }

  // --- matching ---------------------------------------------------------------------------------
  // Matches against the placed frames [from, to) (all by default), nearest by GNSS first.
  std::vector<PairLink> verified_links(const Frame& frame, PlacementResult& result, std::size_t from = 0,
                                       std::size_t to = SIZE_MAX) const {
    to = std::min(to, frames_.size());
    std::vector<int> candidates;
    for (std::size_t j = from; j < to; ++j) candidates.push_back(static_cast<int>(j));
    const auto distance_m = [&](int j) {
      const Frame& other = frames_[static_cast<std::size_t>(j)];
      if (!frame.has_gnss || !other.has_gnss) return -1.0;
      return (other.gnss_enu_m - frame.gnss_enu_m).head<2>().norm();
    };
    // Nearest by GNSS first; without GNSS, the most recent first.
    std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) {
      const double da = distance_m(a), db = distance_m(b);
      if (da >= 0.0 && db >= 0.0) return da < db;
      return a > b;
    });
    const double reach_m = max_pair_distance_m();  // a median over the frames: once per new frame
    std::vector<PairLink> links;
    for (const int j : candidates) {
      if (result.pairs_tried >= config_.max_pairs) break;
      if (distance_m(j) > reach_m) continue;
      ++result.pairs_tried;
      const Frame& other = frames_[static_cast<std::size_t>(j)];
      const std::vector<FeatureMatch> putative = match_features(frame.features, other.features, config_.ratio);
      PairVerification v = verify_pair(frame.features, other.features, putative, nominal_.f_px, config_.ransac_threshold_px);
      if (v.inliers.size() < config_.min_inliers) continue;
      ++result.pairs_verified;
      links.push_back({j, std::move(v)});
    }
    std::stable_sort(links.begin(), links.end(), [](const PairLink& a, const PairLink& b) {
      return a.verification.inliers.size() > b.verification.inliers.size();
    });
    return links;
  }

  // --- placement --------------------------------------------------------------------------------
  // The new frame's pose from the verified motion to a placed frame j; the motion's length from GNSS.
  void place_relative(std::size_t f, std::size_t j, const PairLink& link, const Frame& frame) {
    // verify_pair gives x_j = R x_new + t (a = new, b = j): invert to the new frame's pose.
    // The inverse built from the quaternion: GCC's -O1 -Wmaybe-uninitialized misreads Eigen's aliasing
    // check on a transposed 3x3 here (debug preset).
    const Eigen::Quaterniond q_new_j = Eigen::Quaterniond(link.verification.R_b_a).conjugate();
    const Eigen::Matrix3d R_new_j = q_new_j.toRotationMatrix();
    const Eigen::Vector3d t_new_j = -(q_new_j * link.verification.t_b_a);
    double scale_m = last_baseline_m_;
    if (frame.has_gnss && frames_[j].has_gnss) scale_m = (frame.gnss_enu_m - frames_[j].gnss_enu_m).norm();
    const Eigen::Matrix3d R_cw = R_new_j * R_camera_world(j);
    const Eigen::Vector3d c = centre(j) - scale_m * R_cw.transpose() * t_new_j;
    set_pose(f, R_cw, c);
    last_baseline_m_ = scale_m;
  }

  // On failure `frame` is handed back unchanged, to start the map itself.
  bool bootstrap(Frame& frame, const PairLink& link, PlacementResult& result) {
    const Frame& first = frames_[0];
    // Motion of the new camera in the first camera's coordinates: x_first = R x_new + t, so the new
    // centre sits at t there.
    const Eigen::Vector3d motion_first = link.verification.t_b_a;
    const Eigen::Vector3d track_world = (frame.has_gnss && first.has_gnss) ? Eigen::Vector3d(frame.gnss_enu_m - first.gnss_enu_m)
                                                                           : Eigen::Vector3d::UnitX();
    const Eigen::Matrix3d R_world_first = bootstrap_R_world_camera(motion_first, track_world);
    set_pose(0, R_world_first.transpose(), first.has_gnss ? first.gnss_enu_m : Eigen::Vector3d::Zero());
    frames_.push_back(std::move(frame));
    poses_.push_back({});
    place_relative(1, 0, link, frames_[1]);
    associate(1, {link});
    result.new_points = triangulate_new(1);
    if (result.new_points < config_.min_pnp_points) {
      frame = std::move(frames_.back());
      frame.track_of.assign(frame.track_of.size(), -1);
      frames_.pop_back();
      poses_.pop_back();
      tracks_.clear();
      points_.clear();
      frames_[0].track_of.assign(frames_[0].track_of.size(), -1);
      return false;
    }
    result.window_rms_px = adjust_window();
    update_ground();
    result.placement = FramePlacement::placed_relative;
    return true;
  }

  bool place(Frame& frame, const std::vector<PairLink>& links, PlacementResult& result) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    std::vector<char> track_used(tracks_.size(), 0);
    std::vector<char> feature_used(frame.features.px.size(), 0);
    for (const PairLink& link : links) {
      const Frame& other = frames_[static_cast<std::size_t>(link.frame)];
      for (const FeatureMatch& m : link.verification.inliers) {
        const int t = other.track_of[static_cast<std::size_t>(m.b)];
        if (t < 0 || tracks_[static_cast<std::size_t>(t)].point < 0) continue;
        if (track_used[static_cast<std::size_t>(t)] || feature_used[static_cast<std::size_t>(m.a)]) continue;
        track_used[static_cast<std::size_t>(t)] = feature_used[static_cast<std::size_t>(m.a)] = 1;
        const Eigen::Vector3d p = point(tracks_[static_cast<std::size_t>(t)].point);
        const Eigen::Vector2d& n = frame.features.normalised[static_cast<std::size_t>(m.a)];
        object.emplace_back(p.x(), p.y(), p.z());
        image.emplace_back(n.x(), n.y());
      }
    }
    result.pnp_correspondences = object.size();
    poses_.push_back({});
    const std::size_t f = poses_.size() - 1;
    if (object.size() >= config_.min_pnp_points) {
      cv::Mat rvec, tvec;
      std::vector<int> inliers;
      const bool ok = cv::solvePnPRansac(object, image, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvec, tvec, false, 500,
                                         static_cast<float>(config_.ransac_threshold_px / nominal_.f_px), 0.999, inliers);
      result.pnp_inliers = inliers.size();
      if (ok && inliers.size() >= config_.min_pnp_points / 2 && inliers.size() * 3 >= object.size()) {
        cv::Mat R;
        cv::Rodrigues(rvec, R);
        Eigen::Matrix3d R_cw;
        Eigen::Vector3d t;
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) R_cw(r, c) = R.at<double>(r, c);
          t(r) = tvec.at<double>(r);
        }
        set_pose(f, R_cw, -R_cw.transpose() * t);
        if (plausible(f, frame)) {
          result.placement = FramePlacement::placed_pnp;
          if (frame.has_gnss && frames_.back().has_gnss) last_baseline_m_ = (frame.gnss_enu_m - frames_.back().gnss_enu_m).norm();
          return true;
        }
      }
    }
    // Too few points reached (or their pose is implausible): the relative motion to a verified
    // frame, scaled by GNSS, best-verified first.
    for (const PairLink& link : links) {
      if (!frame.has_gnss || !frames_[static_cast<std::size_t>(link.frame)].has_gnss) continue;
      place_relative(f, static_cast<std::size_t>(link.frame), link, frame);
      if (!plausible(f, frame)) continue;
      result.placement = FramePlacement::placed_relative;
      return true;
    }
    poses_.pop_back();
    result.placement = FramePlacement::pose_failed;
    result.message = std::to_string(object.size()) + " matches reach triangulated points, " + std::to_string(result.pnp_inliers) +
                     " consistent, and no verified relative motion gives a pose within max_tilt_deg of nadir and "
                     "gnss_gate_m of the GNSS fix";
    return false;
  }

  // A survey camera looks down, within max_tilt_deg of nadir, and sits near its GNSS fix: a pose
  // outside either is a wrong solution (an outlier-driven PnP, the mirror solution of a planar scene).
  bool plausible(std::size_t f, const Frame& frame) const {
    const Eigen::Vector3d optical_axis_world = R_camera_world(f).row(2).transpose();
    if (-optical_axis_world.z() < std::cos(config_.max_tilt_deg * std::numbers::pi / 180.0)) return false;
    return !frame.has_gnss || (centre(f) - frame.gnss_enu_m).norm() <= config_.gnss_gate_m;
  }

  void add_placed(Frame frame, const std::vector<PairLink>& links, PlacementResult& result) {
    frames_.push_back(std::move(frame));
    const int f = static_cast<int>(frames_.size()) - 1;
    associate(f, links);
    result.new_points = triangulate_new(f);
    result.window_rms_px = adjust_window();
    update_ground();
    calibrate_early();
  }

  // The camera is self-calibrated in flight too, over the whole block once it holds enough frames
  // (twice, as it grows), so that what is mapped in flight uses the calibrated focal length: 2 % of f
  // is 1.4 m of height at 70 m.
  // Every global_adjustment_every frames after that, the whole block is adjusted again (camera held),
  // so that the frames about to be mapped sit where the final adjustment will leave them, not where a
  // window held by older frames put them.
  void calibrate_early() {
    const std::size_t n = frames_.size();
    const bool calibrate = config_.self_calibrate && (n == config_.early_calibration_frames || n == 3 * config_.early_calibration_frames);
    const bool periodic = config_.global_adjustment_every > 0 && n > 3 * config_.early_calibration_frames &&
                          n % config_.global_adjustment_every == 0;
    if (!calibrate && !periodic) return;
    std::vector<bool> variable(n, true);
    if (!gnss_priors_active()) variable[0] = false;
    run_bundle(variable, calibrate, calibrate ? 30 : 15);
    remove_outliers(variable);
  }

  // A frame that matched nothing may still match a frame placed after it (a low-texture frame and
  // its successor along the strip): the unplaced ones wait, at most max_pending, oldest dropped.
  void keep_pending(Frame frame) {
    if (config_.max_pending == 0) return;
    if (pending_.size() >= config_.max_pending) pending_.erase(pending_.begin());
    pending_.push_back(std::move(frame));
  }

  // Each waiting frame is matched against the frames placed since it last tried (first the newest);
  // one that verifies is placed with all its links. Repeats while frames get placed.
  std::size_t retry_pending() {
    std::size_t placed = 0;
    std::size_t fresh_from = frames_.size() - 1;
    while (!pending_.empty() && fresh_from < frames_.size()) {
      const std::size_t fresh_to = frames_.size();
      for (std::size_t k = 0; k < pending_.size();) {
        PlacementResult probe;
        if (verified_links(pending_[k], probe, fresh_from, fresh_to).empty()) {
          ++k;
          continue;
        }
        PlacementResult r;
        const std::vector<PairLink> links = verified_links(pending_[k], r, 0, frames_.size());
        if (links.empty() || !place(pending_[k], links, r)) {
          ++k;
          continue;
        }
        Frame frame = std::move(pending_[k]);
        pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(k));
        add_placed(std::move(frame), links, r);
        ++placed;
      }
      fresh_from = fresh_to;
    }
    return placed;
  }

  // --- tracks -----------------------------------------------------------------------------------
  bool track_has_frame(const Track& t, int f) const {
    return std::any_of(t.observations.begin(), t.observations.end(), [f](const Observation& o) { return o.frame == f; });
  }

  // The new frame's verified matches join the tracks of the frames they matched; a match to a
  // triangulated point that the new pose does not reproject near it is an outlier and joins nothing.
  void associate(int f, const std::vector<PairLink>& links) {
    Frame& frame = frames_[static_cast<std::size_t>(f)];
    const double gate_px = 2.0 * config_.max_reprojection_px;
    for (const PairLink& link : links) {
      Frame& other = frames_[static_cast<std::size_t>(link.frame)];
      for (const FeatureMatch& m : link.verification.inliers) {
        int& t_new = frame.track_of[static_cast<std::size_t>(m.a)];
        int& t_other = other.track_of[static_cast<std::size_t>(m.b)];
        if (t_new >= 0 && t_other >= 0) continue;  // both already tracked: never merge
        if (t_other >= 0) {
          Track& t = tracks_[static_cast<std::size_t>(t_other)];
          if (track_has_frame(t, f)) continue;
          if (t.point >= 0 && reprojection_px(static_cast<std::size_t>(f), point(t.point), frame.features.px[static_cast<std::size_t>(m.a)]) > gate_px) continue;
          t.observations.push_back({f, m.a});
          t_new = t_other;
        } else if (t_new >= 0) {
          Track& t = tracks_[static_cast<std::size_t>(t_new)];
          if (track_has_frame(t, link.frame)) continue;
          t.observations.push_back({link.frame, m.b});
          t_other = t_new;
        } else {
          tracks_.push_back({{{link.frame, m.b}, {f, m.a}}, -1});
          t_new = t_other = static_cast<int>(tracks_.size()) - 1;
        }
      }
    }
  }

  // Points for the new frame's tracks that have none yet: the widest-angle pair of observations,
  // kept when every observation reprojects within max_reprojection_px.
  std::size_t triangulate_new(int f) {
    std::size_t added = 0;
    const Frame& frame = frames_[static_cast<std::size_t>(f)];
    for (const int ti : frame.track_of) {
      if (ti < 0) continue;
      Track& t = tracks_[static_cast<std::size_t>(ti)];
      if (t.point >= 0 || t.observations.size() < 2) continue;
      double best_angle = -1.0;
      Eigen::Vector3d best_p;
      for (std::size_t a = 0; a < t.observations.size(); ++a) {
        for (std::size_t b = a + 1; b < t.observations.size(); ++b) {
          const Observation& oa = t.observations[a];
          const Observation& ob = t.observations[b];
          const CameraPose pa = camera_pose(static_cast<std::size_t>(oa.frame)), pb = camera_pose(static_cast<std::size_t>(ob.frame));
          Eigen::Vector3d p;
          if (!triangulate_two_view(pa, frames_[static_cast<std::size_t>(oa.frame)].features.normalised[static_cast<std::size_t>(oa.feature)],
                                    pb, frames_[static_cast<std::size_t>(ob.frame)].features.normalised[static_cast<std::size_t>(ob.feature)], p)) {
            continue;
          }
          const double angle = triangulation_angle_deg(pa, pb, p);
          if (angle > best_angle) {
            best_angle = angle;
            best_p = p;
          }
        }
      }
      if (best_angle < config_.min_triangulation_deg) continue;
      const bool consistent = std::all_of(t.observations.begin(), t.observations.end(), [&](const Observation& o) {
        return reprojection_px(static_cast<std::size_t>(o.frame), best_p,
                               frames_[static_cast<std::size_t>(o.frame)].features.px[static_cast<std::size_t>(o.feature)]) <= config_.max_reprojection_px;
      });
      if (!consistent || !plausible_point(t, best_p)) continue;
      points_.push_back({best_p.x(), best_p.y(), best_p.z()});
      t.point = static_cast<int>(points_.size()) - 1;
      ++added;
    }
    return added;
  }

  // A point of the ground lies below every camera that sees it, at no more than max_depth_ratio
  // times that camera's height above the ground: a narrow-angle pair can put a mismatch hundreds of
  // metres deep while reprojecting within a few pixels. (Until the ground is known, anything goes.)
  bool plausible_point(const Track& t, const Eigen::Vector3d& p) const {
    if (!ground_known_) return true;
    return std::all_of(t.observations.begin(), t.observations.end(), [&](const Observation& o) {
      const std::size_t f = static_cast<std::size_t>(o.frame);
      const double height_m = centre(f).z() - ground_z_m_;
      const double depth_m = (R_camera_world(f) * (p - centre(f))).z();
      return p.z() < centre(f).z() && height_m > 0.0 && depth_m <= config_.max_depth_ratio * height_m;
    });
  }

  // The ground height: the median height of the points, refreshed every few frames.
  void update_ground() {
    if (points_.empty() || (ground_known_ && frames_.size() % 8 != 0)) return;
    std::vector<double> z;
    for (const Track& t : tracks_) {
      if (t.point >= 0) z.push_back(points_[static_cast<std::size_t>(t.point)][2]);
    }
    if (z.size() < config_.min_pnp_points) return;
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
    ground_z_m_ = z[z.size() / 2];
    ground_known_ = true;
  }

  // --- adjustment -------------------------------------------------------------------------------
  BaSummary run_bundle(const std::vector<bool>& variable, bool refine_camera, int iterations) {
    BaProblem problem;
    problem.poses = &poses_;
    problem.points = &points_;
    problem.camera = &camera_;
    problem.cx_px = nominal_.cx_px;
    problem.cy_px = nominal_.cy_px;
    problem.frame_variable = variable;
    problem.refine_camera = refine_camera;
    problem.nominal_f_px = nominal_.f_px;
    problem.focal_prior_sigma = config_.focal_prior_sigma;
    for (const Track& t : tracks_) {
      if (t.point < 0) continue;
      const bool touches_variable = std::any_of(t.observations.begin(), t.observations.end(),
                                                [&](const Observation& o) { return variable[static_cast<std::size_t>(o.frame)]; });
      if (!touches_variable) continue;
      const Eigen::Vector3d p = point(t.point);
      for (const Observation& o : t.observations) {
        const Eigen::Vector2d& px = frames_[static_cast<std::size_t>(o.frame)].features.px[static_cast<std::size_t>(o.feature)];
        if (!std::isfinite(reprojection_px(static_cast<std::size_t>(o.frame), p, px))) continue;  // behind the camera
        problem.observations.push_back({o.frame, t.point, px});
      }
    }
    if (gnss_priors_active()) {
      for (std::size_t f = 0; f < frames_.size(); ++f) {
        if (!variable[f] || !frames_[f].has_gnss) continue;
        problem.gnss.push_back({static_cast<int>(f), frames_[f].gnss_enu_m, config_.gnss_sigma_horizontal_m, config_.gnss_sigma_vertical_m});
      }
    }
    BaOptions options;
    options.max_iterations = iterations;
    options.huber_px = config_.max_reprojection_px / 2.0;
    return solve_bundle(problem, options);
  }

  // Observations of variable frames that reproject beyond max_reprojection_px leave their tracks; a
  // track left with fewer than two loses its point.
  void remove_outliers(const std::vector<bool>& variable) {
    for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
      Track& t = tracks_[ti];
      if (t.point < 0) continue;
      const Eigen::Vector3d p = point(t.point);
      auto keep_end = std::remove_if(t.observations.begin(), t.observations.end(), [&](const Observation& o) {
        if (!variable[static_cast<std::size_t>(o.frame)]) return false;
        const bool outlier = reprojection_px(static_cast<std::size_t>(o.frame), p,
                                             frames_[static_cast<std::size_t>(o.frame)].features.px[static_cast<std::size_t>(o.feature)]) >
                             config_.max_reprojection_px;
        if (outlier) frames_[static_cast<std::size_t>(o.frame)].track_of[static_cast<std::size_t>(o.feature)] = -1;
        return outlier;
      });
      t.observations.erase(keep_end, t.observations.end());
      // Its storage stays: points are never renumbered.
      if (t.observations.size() < 2 || !plausible_point(t, p)) t.point = -1;
    }
  }

  double adjust_window() {
    std::vector<bool> variable(frames_.size(), false);
    const std::size_t n = std::min(config_.window_frames, frames_.size());
    for (std::size_t k = 0; k < n; ++k) variable[frames_.size() - 1 - k] = true;
    // Until the window slides, the first frame holds the gauge (GNSS along one line fixes no roll).
    if (n == frames_.size()) variable[0] = false;
    const BaSummary s = run_bundle(variable, false, 10);
    remove_outliers(variable);
    return s.final_rms_px;
  }

  // --- georeference -----------------------------------------------------------------------------
  // Once the GNSS positions span a plane, Umeyama's similarity carries the block onto them (it fixes
  // the roll about the first strip, which GNSS along one line left to the nadir guess). `refined`
  // keeps refining through the GNSS priors of every adjustment; `fixed` drops them from here on.
  bool maybe_georeference() {
    if (georeference_fixed_) return false;
    std::vector<Eigen::Vector3d> centres, gnss;
    for (std::size_t f = 0; f < frames_.size(); ++f) {
      if (!frames_[f].has_gnss) continue;
      centres.push_back(centre(f));
      gnss.push_back(frames_[f].gnss_enu_m);
    }
    if (centres.size() < config_.georeference_min_frames) return false;
    const GeoreferenceFit fit = fit_georeference_robust(centres, gnss, config_.georeference_min_spread_m);
    if (fit.degenerate) return false;
    georeference_fixed_ = true;
    const eval::SimilarityTransform& s = fit.similarity;
    for (std::size_t f = 0; f < frames_.size(); ++f) set_pose(f, R_camera_world(f) * s.R_dst_src.transpose(), s.apply(centre(f)));
    for (auto& p : points_) {
      const Eigen::Vector3d q = s.apply(Eigen::Vector3d(p[0], p[1], p[2]));
      p = {q.x(), q.y(), q.z()};
    }
    last_baseline_m_ *= s.scale;
    return true;
  }

  ReconstructionConfig config_;
  FeatureDetector detector_;
  std::size_t inputs_ = 0;
  bool camera_set_ = false;
  SurveyCamera nominal_;
  std::array<double, 3> camera_{};  // f_px, k1, k2
  std::vector<Frame> frames_;
  std::vector<std::array<double, 6>> poses_;
  std::vector<std::array<double, 3>> points_;
  std::vector<Track> tracks_;
  std::vector<Frame> pending_;
  double last_baseline_m_ = 1.0;
  bool georeference_fixed_ = false;
  bool ground_known_ = false;
  double ground_z_m_ = 0.0;
};

}  // namespace

bool survey_reconstruction_available() { return true; }

core::InitResult<std::unique_ptr<IncrementalReconstruction>> create_reconstruction(const ReconstructionConfig& config) {
  if (config.max_features < config.min_inliers || config.min_inliers < 8 || config.window_frames < 2 || config.max_pairs < 1 ||
      !(config.ratio > 0.0 && config.ratio < 1.0) || !(config.ransac_threshold_px > 0.0) ||
      !(config.gnss_sigma_horizontal_m > 0.0 && config.gnss_sigma_vertical_m > 0.0)) {
    return core::InitError{core::ErrorCode::config_error,
                           "survey reconstruction: max_features >= min_inliers >= 8, window_frames >= 2, max_pairs >= 1, "
                           "0 < ratio < 1 and positive thresholds and GNSS sigmas are required"};
  }
  return std::unique_ptr<IncrementalReconstruction>(new Reconstruction(config));
}

}  // namespace strata::estimator::survey

#include "strata/estimator/survey/densification.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace strata::estimator::survey {

namespace {

// Fixed bounds of the per-point scratch (the config is clamped to them).
constexpr int kMaxNeighbours = 32;
constexpr int kMaxPlaneTiePoints = 32;

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

bool image_fits(const Image8* image, int channels, const SurveyCamera& camera) {
  return image != nullptr && !image->empty() && image->channels == channels && image->width == camera.width_px &&
         image->height == camera.height_px &&
         image->pixels.size() == static_cast<std::size_t>(image->width) * static_cast<std::size_t>(image->height) *
                                     static_cast<std::size_t>(channels);
}

bool view_usable(const PosedView& view) {
  return view.camera.valid() && image_fits(view.grey, 1, view.camera) && view.T_world_camera.matrix().allFinite();
}

// Bilinear grey value; the caller keeps (x, y) inside [0, w - 1) x [0, h - 1).
double sample(const Image8& grey, double x, double y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const std::uint8_t* r0 = grey.row(y0) + x0;
  const std::uint8_t* r1 = grey.row(y0 + 1) + x0;
  const double top = (1.0 - fx) * r0[0] + fx * r0[1];
  const double bottom = (1.0 - fx) * r1[0] + fx * r1[1];
  return (1.0 - fy) * top + fy * bottom;
}

bool inside(const SurveyCamera& camera, const Eigen::Vector2d& px, double margin_px) {
  return px.x() >= margin_px && px.y() >= margin_px && px.x() < camera.width_px - 1 - margin_px &&
         px.y() < camera.height_px - 1 - margin_px;
}

// The unit ray of a pixel in the world frame.
Eigen::Vector3d ray_world(const PosedView& view, const Eigen::Vector2d& px) {
  const Eigen::Vector2d xy = view.camera.undistort(px);
  return (view.T_world_camera.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)).normalized();
}

bool project_world(const PosedView& view, const Eigen::Vector3d& p_world, Eigen::Vector2d& px) {
  return view.camera.project(view.T_world_camera.inverse() * p_world, px);
}

// Range along the ray (origin, direction) to the plane (point, normal); false when it misses.
bool cut_plane(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Eigen::Vector3d& plane_point,
               const Eigen::Vector3d& plane_normal, double& range_m) {
  const double denom = plane_normal.dot(direction);
  if (std::fabs(denom) < 1e-9) return false;
  range_m = plane_normal.dot(plane_point - origin) / denom;
  return range_m > 0.0 && std::isfinite(range_m);
}

}  // namespace

struct Densifier::Hypothesis {
  double range_m = 0.0;  // along the reference ray
  double sigma_m = 0.0;
};

Densifier::Densifier(const DensificationConfig& config) : config_(config) {
  config_.max_neighbours = std::clamp(config_.max_neighbours, 0, kMaxNeighbours);
  config_.plane_tie_points = std::clamp(config_.plane_tie_points, 1, kMaxPlaneTiePoints);
  config_.max_grid_points = std::max(config_.max_grid_points, 0);
  config_.max_tie_points = std::max(config_.max_tie_points, 0);
  config_.grid_step_px = std::max(config_.grid_step_px, 1);
  config_.patch_radius_px = std::max(config_.patch_radius_px, 1);
  config_.search_range_px = std::max(config_.search_range_px, 1.0);
  config_.plane_radius_px = std::max(config_.plane_radius_px, 1.0);
  const int edge = 2 * config_.patch_radius_px + 1;
  ref_patch_.resize(static_cast<std::size_t>(edge * edge));
  candidate_patch_.resize(ref_patch_.size());
  scores_.resize(static_cast<std::size_t>(2 * static_cast<int>(std::ceil(config_.search_range_px)) + 1));
  usable_neighbours_.reserve(static_cast<std::size_t>(config_.max_neighbours));
  bucket_items_.reserve(static_cast<std::size_t>(config_.max_tie_points));
  bucket_of_tie_.reserve(static_cast<std::size_t>(config_.max_tie_points));
  result_.points.reserve(static_cast<std::size_t>(config_.max_grid_points) + static_cast<std::size_t>(config_.max_tie_points));
}

void Densifier::bucket_tie_points(const PosedView& reference, std::span<const TiePoint> tie_points) {
  const double cell = config_.plane_radius_px;
  bucket_cols_ = static_cast<int>(std::ceil(reference.camera.width_px / cell));
  bucket_rows_ = static_cast<int>(std::ceil(reference.camera.height_px / cell));
  const auto buckets = static_cast<std::size_t>(bucket_cols_) * static_cast<std::size_t>(bucket_rows_);
  bucket_start_.assign(buckets + 1, 0);  // grows only for a larger image than any before
  ties_ = tie_points.first(std::min(tie_points.size(), static_cast<std::size_t>(config_.max_tie_points)));
  bucket_of_tie_.clear();
  for (const TiePoint& t : ties_) {
    int b = -1;
    if (t.px_reference.allFinite() && finite(t.p_world) && inside(reference.camera, t.px_reference, 0.0)) {
      b = static_cast<int>(t.px_reference.y() / cell) * bucket_cols_ + static_cast<int>(t.px_reference.x() / cell);
      ++bucket_start_[static_cast<std::size_t>(b) + 1];
    }
    bucket_of_tie_.push_back(b);
  }
  for (std::size_t b = 0; b < buckets; ++b) bucket_start_[b + 1] += bucket_start_[b];
  bucket_items_.assign(static_cast<std::size_t>(bucket_start_[buckets]), 0);
  // Fill back to front so each bucket lists its tie points in input order.
  for (int k = static_cast<int>(ties_.size()) - 1; k >= 0; --k) {
    const int b = bucket_of_tie_[static_cast<std::size_t>(k)];
    if (b >= 0) bucket_items_[static_cast<std::size_t>(--bucket_start_[static_cast<std::size_t>(b) + 1])] = k;
  }
  // After the fill, bucket_start_[b + 1] is bucket b's first item: shift down so [start[b], start[b + 1])
  // is bucket b.
  for (std::size_t b = 0; b < buckets; ++b) bucket_start_[b] = bucket_start_[b + 1];
  bucket_start_[buckets] = static_cast<int>(bucket_items_.size());
}

bool Densifier::local_plane(const PosedView& reference, const Eigen::Vector2d& px, Eigen::Vector3d& point,
                            Eigen::Vector3d& normal) const {
  // The nearest tie points within the radius, kept sorted in a fixed array.
  std::array<std::pair<double, int>, kMaxPlaneTiePoints> nearest{};
  int found = 0;
  const double radius2 = config_.plane_radius_px * config_.plane_radius_px;
  const int bx = static_cast<int>(px.x() / config_.plane_radius_px);
  const int by = static_cast<int>(px.y() / config_.plane_radius_px);
  for (int row = std::max(by - 1, 0); row <= std::min(by + 1, bucket_rows_ - 1); ++row) {
    for (int col = std::max(bx - 1, 0); col <= std::min(bx + 1, bucket_cols_ - 1); ++col) {
      const auto b = static_cast<std::size_t>(row * bucket_cols_ + col);
      for (int item = bucket_start_[b]; item < bucket_start_[b + 1]; ++item) {
        const int k = bucket_items_[static_cast<std::size_t>(item)];
        const double d2 = (ties_[static_cast<std::size_t>(k)].px_reference - px).squaredNorm();
        if (d2 > radius2) continue;
        if (found == config_.plane_tie_points && d2 >= nearest[static_cast<std::size_t>(found - 1)].first) continue;
        int at = found < config_.plane_tie_points ? found++ : found - 1;
        while (at > 0 && nearest[static_cast<std::size_t>(at - 1)].first > d2) {
          nearest[static_cast<std::size_t>(at)] = nearest[static_cast<std::size_t>(at - 1)];
          --at;
        }
        nearest[static_cast<std::size_t>(at)] = {d2, k};
      }
    }
  }
  if (found == 0) return false;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int n = 0; n < found; ++n) centroid += ties_[static_cast<std::size_t>(nearest[static_cast<std::size_t>(n)].second)].p_world;
  centroid /= found;
  point = centroid;
  // Too few or nearly collinear points fix no tilt: a plane facing the camera through their centroid.
  normal = reference.T_world_camera.linear().col(2);
  if (found < 3) return true;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int n = 0; n < found; ++n) {
    const Eigen::Vector3d d = ties_[static_cast<std::size_t>(nearest[static_cast<std::size_t>(n)].second)].p_world - centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d values = eig.eigenvalues();  // ascending
  if (values(1) > 0.05 * values(2) && values(1) > 1e-6) normal = eig.eigenvectors().col(0);
  return true;
}

bool Densifier::reference_patch(const Image8& grey, const Eigen::Vector2d& px) {
  const int r = config_.patch_radius_px;
  double sum = 0.0;
  std::size_t i = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      ref_patch_[i] = sample(grey, px.x() + dx, px.y() + dy);
      sum += ref_patch_[i++];
    }
  const double mean = sum / static_cast<double>(ref_patch_.size());
  double ss = 0.0;
  for (double& v : ref_patch_) {
    v -= mean;
    ss += v * v;
  }
  if (std::sqrt(ss / static_cast<double>(ref_patch_.size())) < config_.min_patch_stddev || !(ss > 0.0)) return false;
  const double inv = 1.0 / std::sqrt(ss);
  for (double& v : ref_patch_) v *= inv;
  return true;
}

int Densifier::match_into_neighbours(const PosedView& reference, std::span<const PosedView* const> neighbours,
                                     const Eigen::Vector2d& px, const Eigen::Vector3d& plane_point,
                                     const Eigen::Vector3d& plane_normal, Hypothesis* hypotheses) {
  const Eigen::Vector3d origin = reference.T_world_camera.translation();
  const Eigen::Vector3d direction = ray_world(reference, px);
  double range_m = 0.0;
  if (!cut_plane(origin, direction, plane_point, plane_normal, range_m)) return -1;
  const int r = config_.patch_radius_px;
  const int steps = static_cast<int>(std::ceil(config_.search_range_px));
  const double sigma_px_base = config_.match_sigma_px;
  const double min_cos = std::cos(config_.min_triangulation_angle_deg * std::numbers::pi / 180.0);
  int count = 0;
  for (const PosedView* view_ptr : neighbours) {
    const PosedView& view = *view_ptr;
    ++result_.counts.searches;
    // The homography's prediction, and its local affine part by central differences over the patch.
    Eigen::Vector2d predicted, lo, hi;
    const Eigen::Vector3d p_predicted = origin + range_m * direction;
    if (!project_world(view, p_predicted, predicted) || !inside(view.camera, predicted, 0.0)) {
      ++result_.counts.search_outside_image;
      continue;
    }
    Eigen::Matrix2d warp;
    bool warp_ok = true;
    for (int axis = 0; axis < 2 && warp_ok; ++axis) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step(axis) = r;
      double range_lo = 0.0, range_hi = 0.0;
      const Eigen::Vector3d ray_lo = ray_world(reference, px - step), ray_hi = ray_world(reference, px + step);
      warp_ok = cut_plane(origin, ray_lo, plane_point, plane_normal, range_lo) &&
                cut_plane(origin, ray_hi, plane_point, plane_normal, range_hi) &&
                project_world(view, origin + range_lo * ray_lo, lo) && project_world(view, origin + range_hi * ray_hi, hi);
      warp.col(axis) = (hi - lo) / (2.0 * r);
    }
    // The epipolar line near the prediction: the reference ray's image around that range.
    const double dr = 1e-3 * range_m;
    warp_ok = warp_ok && project_world(view, origin + (range_m - dr) * direction, lo) &&
              project_world(view, origin + (range_m + dr) * direction, hi);
    const Eigen::Vector2d epipolar = hi - lo;
    if (!warp_ok || !(epipolar.norm() > 1e-9) || !warp.allFinite()) {
      ++result_.counts.search_weak_geometry;
      continue;
    }
    const Eigen::Vector2d along = epipolar.normalized();
    // Every sample of every candidate patch must stay inside the neighbour.
    const Eigen::Vector2d reach = steps * along.cwiseAbs() + r * (warp.col(0).cwiseAbs() + warp.col(1).cwiseAbs());
    if (!inside(view.camera, predicted - reach, 0.0) || !inside(view.camera, predicted + reach, 0.0)) {
      ++result_.counts.search_outside_image;
      continue;
    }
    int best = -1;
    for (int s = -steps; s <= steps; ++s) {
      const Eigen::Vector2d centre = predicted + s * along;
      double sum = 0.0;
      std::size_t i = 0;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const Eigen::Vector2d q = centre + warp * Eigen::Vector2d(dx, dy);
          candidate_patch_[i] = sample(*view.grey, q.x(), q.y());
          sum += candidate_patch_[i++];
        }
      const double mean = sum / static_cast<double>(candidate_patch_.size());
      double ss = 0.0, dot = 0.0;
      for (std::size_t k = 0; k < candidate_patch_.size(); ++k) {
        const double v = candidate_patch_[k] - mean;
        ss += v * v;
        dot += v * ref_patch_[k];
      }
      const auto slot = static_cast<std::size_t>(s + steps);
      scores_[slot] = ss > 1e-12 ? dot / std::sqrt(ss) : -1.0;
      if (best < 0 || scores_[slot] > scores_[static_cast<std::size_t>(best)]) best = static_cast<int>(slot);
    }
    const double peak = scores_[static_cast<std::size_t>(best)];
    if (peak < config_.min_ncc) {
      ++result_.counts.search_low_ncc;
      continue;
    }
    if (best == 0 || best == 2 * steps) {
      ++result_.counts.search_at_range_end;
      continue;
    }
    const double before = scores_[static_cast<std::size_t>(best - 1)], after = scores_[static_cast<std::size_t>(best + 1)];
    const double curvature = before - 2.0 * peak + after;
    const double offset = curvature < 0.0 ? std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5) : 0.0;
    const Eigen::Vector2d matched = predicted + (best - steps + offset) * along;
    // The closest point of the reference ray to the neighbour's ray through the match.
    const Eigen::Vector3d other_origin = view.T_world_camera.translation();
    const Eigen::Vector3d other = ray_world(view, matched);
    const double b = direction.dot(other);
    const Eigen::Vector3d w = origin - other_origin;
    if (b > min_cos) {
      ++result_.counts.search_weak_geometry;
      continue;
    }
    const double match_range_m = (b * other.dot(w) - direction.dot(w)) / (1.0 - b * b);
    // The depth error of the match's pixel error: pixels per metre along the ray at that range.
    Eigen::Vector2d at, beyond;
    const double probe_m = 1e-3 * std::max(match_range_m, 1e-3);
    if (!(match_range_m > 0.0) || !project_world(view, origin + match_range_m * direction, at) ||
        !project_world(view, origin + (match_range_m + probe_m) * direction, beyond)) {
      ++result_.counts.search_weak_geometry;
      continue;
    }
    const double px_per_m = (beyond - at).norm() / probe_m;
    const double sigma_px = sigma_px_base * (1.0 + (1.0 - peak) / std::max(1.0 - config_.min_ncc, 1e-3));
    ++result_.counts.search_matched;
    hypotheses[count++] = {match_range_m, sigma_px / px_per_m};
  }
  return count;
}

void Densifier::emit(const PosedView& reference, const Eigen::Vector2d& px, const Eigen::Vector3d& p_world,
                     double variance_m2, int supporting_views, bool from_tie_point) {
  DensePoint point;
  point.p_world = p_world;
  point.variance_m2 = variance_m2;
  point.supporting_views = static_cast<std::uint8_t>(supporting_views);
  point.from_tie_point = from_tie_point;
  const int x = static_cast<int>(std::lround(px.x())), y = static_cast<int>(std::lround(px.y()));
  if (result_.coloured) {
    const std::uint8_t* c = reference.colour->row(y) + 3 * x;
    point.rgb = {c[0], c[1], c[2]};
  } else {
    const std::uint8_t g = reference.grey->row(y)[x];
    point.rgb = {g, g, g};
  }
  result_.points.push_back(point);
}

namespace {

// The largest set of hypotheses that agree with one of them (ties: the most precise one), fused by
// inverse variance. `anchor_m` >= 0 checks against that range instead (a tie point's).
struct Support {
  int views = 0;
  double range_m = 0.0;
  double variance_m2 = 0.0;
};

template <typename H>
Support best_support(const H* h, int count, double anchor_m, const DensificationConfig& config) {
  Support best;
  double best_sigma = 0.0;
  const int candidates = anchor_m >= 0.0 ? 1 : count;
  for (int i = 0; i < candidates; ++i) {
    const double centre_m = anchor_m >= 0.0 ? anchor_m : h[i].range_m;
    const double centre_sigma = anchor_m >= 0.0 ? 0.0 : h[i].sigma_m;
    int views = 0;
    double info = 0.0, weighted = 0.0;
    for (int k = 0; k < count; ++k) {
      const double tolerance_m = std::max(config.agreement_relative * centre_m,
                                          config.agreement_sigma * std::hypot(centre_sigma, h[k].sigma_m));
      if (std::fabs(h[k].range_m - centre_m) > tolerance_m) continue;
      ++views;
      const double w = 1.0 / (h[k].sigma_m * h[k].sigma_m);
      info += w;
      weighted += w * h[k].range_m;
    }
    if (views > best.views || (views == best.views && views > 0 && centre_sigma < best_sigma)) {
      best = {views, weighted / info, 1.0 / info};
      best_sigma = centre_sigma;
    }
  }
  return best;
}

}  // namespace

core::Status Densifier::densify(const PosedView& reference, std::span<const PosedView> neighbours,
                                std::span<const TiePoint> tie_points) {
  result_.points.clear();
  result_.counts = {};
  result_.coloured = false;
  if (!view_usable(reference))
    return {core::ErrorCode::invalid_argument,
            "densification: the reference view needs a valid camera, a finite pose and a one-channel grey image of "
            "the camera's size"};
  if (reference.colour != nullptr) {
    if (!image_fits(reference.colour, 3, reference.camera))
      return {core::ErrorCode::invalid_argument,
              "densification: the reference's colour image is not three channels of the camera's size"};
    result_.coloured = true;
  }
  usable_neighbours_.clear();
  for (const PosedView& view : neighbours) {
    if (view_usable(view) && static_cast<int>(usable_neighbours_.size()) < config_.max_neighbours)
      usable_neighbours_.push_back(&view);
    else
      ++result_.counts.neighbours_skipped;
  }
  bucket_tie_points(reference, tie_points);
  result_.counts.tie_points_over_cap = tie_points.size() - ties_.size();

  std::array<Hypothesis, kMaxNeighbours> hypotheses;
  const std::span<const PosedView* const> views(usable_neighbours_);
  const double margin = config_.patch_radius_px + 1.0;
  const Eigen::Vector3d origin = reference.T_world_camera.translation();

  // The sparse points: kept at the bundle adjustment's position where enough neighbours agree with its
  // range; the variance is that of the supporting matches.
  for (std::size_t k = 0; k < ties_.size(); ++k) {
    ++result_.counts.tie_points_tried;
    const TiePoint& tie = ties_[k];
    Eigen::Vector3d plane_point, plane_normal;
    if (bucket_of_tie_[k] < 0 || !inside(reference.camera, tie.px_reference, margin) ||
        !local_plane(reference, tie.px_reference, plane_point, plane_normal) ||
        !reference_patch(*reference.grey, tie.px_reference)) {
      ++result_.counts.tie_points_rejected;
      continue;
    }
    const double anchor_m = (tie.p_world - origin).dot(ray_world(reference, tie.px_reference));
    const int count = anchor_m > 0.0 ? match_into_neighbours(reference, views, tie.px_reference, tie.p_world,
                                                             plane_normal, hypotheses.data())
                                      : -1;
    const Support support = count > 0 ? best_support(hypotheses.data(), count, anchor_m, config_) : Support{};
    if (support.views < config_.min_supporting_views) {
      ++result_.counts.tie_points_rejected;
      continue;
    }
    ++result_.counts.tie_points_kept;
    emit(reference, tie.px_reference, tie.p_world, support.variance_m2, support.views, true);
  }

  // The grid: rows and columns every grid_step_px, starting where a patch fits.
  const int step = config_.grid_step_px;
  const int first = static_cast<int>(margin);
  for (int y = first; y < reference.camera.height_px - first - 1; y += step) {
    for (int x = first; x < reference.camera.width_px - first - 1; x += step) {
      if (static_cast<int>(result_.counts.grid_points_tried) >= config_.max_grid_points) {
        ++result_.counts.grid_points_over_cap;
        continue;
      }
      ++result_.counts.grid_points_tried;
      const Eigen::Vector2d px(x, y);
      Eigen::Vector3d plane_point, plane_normal;
      if (!local_plane(reference, px, plane_point, plane_normal)) {
        ++result_.counts.rejected_no_plane;
        continue;
      }
      if (!reference_patch(*reference.grey, px)) {
        ++result_.counts.rejected_low_texture;
        continue;
      }
      const int count = match_into_neighbours(reference, views, px, plane_point, plane_normal, hypotheses.data());
      if (count < 0) {
        ++result_.counts.rejected_no_plane;
        continue;
      }
      if (count == 0) {
        ++result_.counts.rejected_no_match;
        continue;
      }
      ++result_.counts.grid_points_matched;
      const Support support = best_support(hypotheses.data(), count, -1.0, config_);
      if (support.views < config_.min_supporting_views) {
        ++result_.counts.rejected_unsupported;
        continue;
      }
      ++result_.counts.grid_points_kept;
      emit(reference, px, origin + support.range_m * ray_world(reference, px), support.variance_m2, support.views,
           false);
    }
  }
  return core::Status::success();
}

}  // namespace strata::estimator::survey

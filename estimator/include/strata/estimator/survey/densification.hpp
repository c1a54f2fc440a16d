#pragma once
// Quasi-dense points for one posed reference view from its posed neighbours (docs/survey.md).
// Paper 000 §III.A–B: besides the sparse tie points, pixels on a constant grid of the reference are
// matched into the other views through the local homography and the epipolar geometry. Here each grid
// pixel's ray is cut with a plane fitted to the nearest tie points; that point, projected into a
// neighbour, is the homography's prediction, and a patch warped by the same plane is searched by
// normalised cross-correlation along the epipolar line around it (bounded range, subpixel by a
// parabola), then triangulated against the reference ray. OpenREALM §3.3's filter decides what is
// kept: a depth only where at least two other frames support it within a tolerance. The sparse tie
// points go through the same check. Pure Eigen: no OpenCV needed.
//
// Work is bounded by the caps in the config, and storage is reserved by the constructor (the tie point
// buckets grow only for a larger image than any before), so a steady stream of frames of one camera
// does not allocate.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "strata/core/status.hpp"
#include "strata/estimator/survey/posed_view.hpp"

namespace strata::estimator::survey {

struct DensificationConfig {
  int grid_step_px = 16;             // paper 000's constant interval; 16 px is a 40 x 30 grid at 640 x 480
  int patch_radius_px = 3;           // 7 x 7 NCC patches
  double search_range_px = 8.0;      // +/- along the epipolar line around the homography's prediction
  double min_ncc = 0.8;
  double min_patch_stddev = 3.0;     // grey levels: flatter reference patches are not matched
  // The local plane: up to plane_tie_points tie points within plane_radius_px of the grid pixel.
  int plane_tie_points = 8;
  double plane_radius_px = 64.0;
  // A match's pixel error (at NCC 1; twice this at min_ncc) turned into a depth error by the geometry.
  double match_sigma_px = 0.3;
  double min_triangulation_angle_deg = 1.0;
  // Agreement of two depths along the reference ray: within this fraction of the depth, or within
  // agreement_sigma of their combined sigma if that is larger.
  double agreement_relative = 0.01;
  double agreement_sigma = 3.0;
  int min_supporting_views = 2;      // OpenREALM: at least two other frames
  // Caps per reference frame.
  int max_grid_points = 8192;
  int max_tie_points = 8192;
  int max_neighbours = 8;
};

struct DensePoint {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  double variance_m2 = 0.0;           // along the reference ray, from the supporting matches
  std::array<std::uint8_t, 3> rgb{};  // the reference's colour at the pixel (its grey without colour)
  std::uint8_t supporting_views = 0;
  bool from_tie_point = false;
};

// Every grid point tried ends in exactly one of kept or a rejected_* count; likewise tie points.
// Searches count per grid point and neighbour.
struct DensificationCounts {
  std::uint64_t grid_points_tried = 0;
  std::uint64_t grid_points_over_cap = 0;       // beyond max_grid_points: not tried
  std::uint64_t grid_points_matched = 0;        // at least one neighbour matched
  std::uint64_t grid_points_kept = 0;
  std::uint64_t rejected_no_plane = 0;          // no tie point near enough, or the ray misses the plane
  std::uint64_t rejected_low_texture = 0;
  std::uint64_t rejected_no_match = 0;          // no neighbour gave a match
  std::uint64_t rejected_unsupported = 0;       // matched, but fewer than min_supporting_views agree
  std::uint64_t tie_points_tried = 0;
  std::uint64_t tie_points_over_cap = 0;
  std::uint64_t tie_points_kept = 0;
  std::uint64_t tie_points_rejected = 0;        // invalid, low texture, or not supported
  std::uint64_t searches = 0;                   // (point, neighbour) pairs searched
  std::uint64_t search_outside_image = 0;       // the prediction or its search range leaves the neighbour
  std::uint64_t search_low_ncc = 0;
  std::uint64_t search_at_range_end = 0;        // best score at the end of the range: no true peak
  std::uint64_t search_weak_geometry = 0;       // rays too parallel to triangulate
  std::uint64_t search_matched = 0;
  std::uint64_t neighbours_skipped = 0;         // invalid image or camera, or beyond max_neighbours
};

struct DensificationResult {
  std::vector<DensePoint> points;  // world frame
  bool coloured = false;           // rgb is the reference's colour image, not its grey
  DensificationCounts counts;
};

class Densifier {
 public:
  explicit Densifier(const DensificationConfig& config);

  const DensificationConfig& config() const { return config_; }

  // Replaces the last result. An unusable reference (no grey image of its camera's size, invalid
  // camera, a colour image of another size) is an error with nothing done; an unusable neighbour is
  // skipped and counted.
  core::Status densify(const PosedView& reference, std::span<const PosedView> neighbours,
                       std::span<const TiePoint> tie_points);
  const DensificationResult& result() const { return result_; }

 private:
  struct Hypothesis;
  void bucket_tie_points(const PosedView& reference, std::span<const TiePoint> tie_points);
  bool local_plane(const PosedView& reference, const Eigen::Vector2d& px, Eigen::Vector3d& point,
                   Eigen::Vector3d& normal) const;
  // Matches one reference pixel into every usable neighbour; the depths along the reference ray.
  int match_into_neighbours(const PosedView& reference, std::span<const PosedView* const> neighbours,
                            const Eigen::Vector2d& px, const Eigen::Vector3d& plane_point,
                            const Eigen::Vector3d& plane_normal, Hypothesis* hypotheses);
  bool reference_patch(const Image8& grey, const Eigen::Vector2d& px);
  void emit(const PosedView& reference, const Eigen::Vector2d& px, const Eigen::Vector3d& p_world,
            double variance_m2, int supporting_views, bool from_tie_point);

  DensificationConfig config_;
  DensificationResult result_;
  // Reference patch, zero mean and unit norm, row-major.
  std::vector<double> ref_patch_;
  std::vector<double> candidate_patch_;
  std::vector<double> scores_;
  // Tie points bucketed by reference pixel (cells of plane_radius_px): a counting sort into
  // bucket_start_ / bucket_items_.
  int bucket_cols_ = 0, bucket_rows_ = 0;
  std::vector<int> bucket_start_;
  std::vector<int> bucket_items_;
  std::vector<int> bucket_of_tie_;
  std::span<const TiePoint> ties_;
  std::vector<const PosedView*> usable_neighbours_;
};

}  // namespace strata::estimator::survey

#pragma once
// The georeference of a reconstruction: the similarity (scale, rotation, translation) that carries
// its camera centres onto their GNSS positions in the survey's ENU frame, by Umeyama's closed form
// (eval::umeyama_alignment; least squares, as OpenREALM §3.2). GNSS positions along one straight line
// leave the rotation about that line free: such a set is refused rather than given an arbitrary roll
// (`degenerate`). Unlike geo::Georeference, which keeps the pairs of a streaming vision estimate, this
// fits the block's current centres: every bundle adjustment moves them.
#include <cstddef>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "strata/estimator/eval/umeyama.hpp"

namespace strata::estimator::survey {

struct GeoreferenceFit {
  eval::SimilarityTransform similarity;  // world (ENU) from the reconstruction's frame
  bool degenerate = true;          // fewer than 3 positions, or the GNSS positions span no plane
  std::size_t points = 0;
  double rms_horizontal_m = 0.0;   // residuals of the aligned centres against GNSS
  double rms_vertical_m = 0.0;
  double max_horizontal_m = 0.0;
};

// min_spread_m: the second principal extent (root mean square about the centroid along the second
// axis) the GNSS positions must have to fix all three rotations.
GeoreferenceFit fit_georeference(std::span<const Eigen::Vector3d> centres_m, std::span<const Eigen::Vector3d> gnss_enu_m,
                                 double min_spread_m);

// The same, leaving out pairs whose residual exceeds three times the median (at least 1 m) and
// fitting again, twice: a few misplaced frames must not tilt the whole block.
GeoreferenceFit fit_georeference_robust(std::span<const Eigen::Vector3d> centres_m, std::span<const Eigen::Vector3d> gnss_enu_m,
                                        double min_spread_m);

}  // namespace strata::estimator::survey

#include "strata/estimator/survey/georeference.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

namespace strata::estimator::survey {

GeoreferenceFit fit_georeference(std::span<const Eigen::Vector3d> centres_m, std::span<const Eigen::Vector3d> gnss_enu_m,
                                 double min_spread_m) {
  GeoreferenceFit fit;
  const std::size_t n = std::min(centres_m.size(), gnss_enu_m.size());
  fit.points = n;
  if (n < 3) return fit;
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(n)), dst(3, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    src.col(static_cast<Eigen::Index>(i)) = centres_m[i];
    dst.col(static_cast<Eigen::Index>(i)) = gnss_enu_m[i];
  }
  // The second principal extent of the GNSS positions: a line has one extent only.
  const Eigen::Vector3d mean = dst.rowwise().mean();
  const Eigen::Matrix3Xd centred = dst.colwise() - mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(centred * centred.transpose() / static_cast<double>(n));
  const double second_extent_m = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  const Eigen::Matrix3Xd src_centred = src.colwise() - src.rowwise().mean();
  if (second_extent_m < min_spread_m || src_centred.norm() < 1e-9) return fit;

  const auto aligned = eval::umeyama_alignment(src, dst, true);
  if (!aligned.ok()) return fit;  // degenerate after all
  fit.similarity = aligned.value();
  fit.degenerate = false;
  double sum_h2 = 0.0, sum_v2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d r = fit.similarity.apply(centres_m[i]) - gnss_enu_m[i];
    const double h2 = r.head<2>().squaredNorm();
    sum_h2 += h2;
    sum_v2 += r.z() * r.z();
    fit.max_horizontal_m = std::max(fit.max_horizontal_m, std::sqrt(h2));
  }
  fit.rms_horizontal_m = std::sqrt(sum_h2 / static_cast<double>(n));
  fit.rms_vertical_m = std::sqrt(sum_v2 / static_cast<double>(n));
  return fit;
}

}  // namespace strata::estimator::survey

namespace strata::estimator::survey {

GeoreferenceFit fit_georeference_robust(std::span<const Eigen::Vector3d> centres_m, std::span<const Eigen::Vector3d> gnss_enu_m,
                                        double min_spread_m) {
  std::vector<Eigen::Vector3d> src(centres_m.begin(), centres_m.end()), dst(gnss_enu_m.begin(), gnss_enu_m.end());
  GeoreferenceFit fit = fit_georeference(src, dst, min_spread_m);
  for (int round = 0; round < 2 && !fit.degenerate; ++round) {
    std::vector<double> residuals;
    for (std::size_t i = 0; i < src.size(); ++i) residuals.push_back((fit.similarity.apply(src[i]) - dst[i]).norm());
    std::vector<double> sorted = residuals;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double limit_m = std::max(1.0, 3.0 * sorted[sorted.size() / 2]);
    std::vector<Eigen::Vector3d> kept_src, kept_dst;
    for (std::size_t i = 0; i < src.size(); ++i) {
      if (residuals[i] > limit_m) continue;
      kept_src.push_back(src[i]);
      kept_dst.push_back(dst[i]);
    }
    if (kept_src.size() == src.size()) break;
    const GeoreferenceFit refit = fit_georeference(kept_src, kept_dst, min_spread_m);
    if (refit.degenerate) break;
    fit = refit;
    src.swap(kept_src);
    dst.swap(kept_dst);
  }
  return fit;
}

}  // namespace strata::estimator::survey

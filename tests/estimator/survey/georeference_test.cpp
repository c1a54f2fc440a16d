// The georeference: Umeyama's similarity recovered exactly, an outlier left out by the robust fit, and
// GNSS positions along a line refused.
#include <vector>

#include <gtest/gtest.h>

#include "strata/estimator/survey/georeference.hpp"

namespace strata::estimator::survey {
namespace {

TEST(SurveyGeoreference, RecoversASimilarityAndRefusesALine) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 8; ++i) {
    src.emplace_back(3.0 * i, (i % 3) * 5.0, 0.1 * i * i);
    dst.push_back(2.5 * (R * src.back()) + Eigen::Vector3d(100.0, -40.0, 7.0));
  }
  const GeoreferenceFit fit = fit_georeference(src, dst, 1.0);
  ASSERT_FALSE(fit.degenerate);
  EXPECT_NEAR(fit.similarity.scale, 2.5, 1e-9);
  EXPECT_LT((fit.similarity.R_dst_src - R).norm(), 1e-9);
  EXPECT_LT(fit.rms_horizontal_m, 1e-9);

  // An outlier among them: the robust fit leaves it out.
  std::vector<Eigen::Vector3d> noisy = dst;
  noisy[4] += Eigen::Vector3d(30.0, 0.0, 0.0);
  EXPECT_GT(fit_georeference(src, noisy, 1.0).max_horizontal_m, 5.0);
  const GeoreferenceFit robust = fit_georeference_robust(src, noisy, 1.0);
  EXPECT_EQ(robust.points, 7u);
  EXPECT_NEAR(robust.similarity.scale, 2.5, 1e-6);

  // Positions along one line fix no roll about it.
  std::vector<Eigen::Vector3d> line_src, line_dst;
  for (int i = 0; i < 8; ++i) {
    line_src.emplace_back(i, 0.0, 0.0);
    line_dst.emplace_back(10.0 * i, 0.0, 50.0);
  }
  EXPECT_TRUE(fit_georeference(line_src, line_dst, 1.0).degenerate);
}

}  // namespace
}  // namespace strata::estimator::survey

#include <gtest/gtest.h>

#include "strata/estimator/stereo/camera_model.hpp"
#include "synthetic_scene.hpp"

namespace strata::estimator::stereo {
namespace {

TEST(CameraModel, UndistortionInvertsTheEurocDistortionOverTheImage) {
  const StereoRig rig = test::euroc_rig();
  for (const PinholeRadtan& c : {rig.cam0, rig.cam1}) {
    double worst_px = 0.0;
    for (int v = 0; v < c.height_px; v += 16) {
      for (int u = 0; u < c.width_px; u += 16) {
        const Eigen::Vector2d raw(u, v);
        const Eigen::Vector2d n = undistort_normalised(c, raw);
        worst_px = std::max(worst_px, (project_distorted(c, Vec3(n.x(), n.y(), 1.0)) - raw).norm());
      }
    }
    EXPECT_LT(worst_px, 1e-6);
  }
}

TEST(CameraModel, RectifiedUvdRoundTrips) {
  const StereoCamera c{436.0, 435.0, 370.0, 250.0, 0.11};
  const Vec3 p(0.4, -0.3, 3.2);
  const Eigen::Vector3d uvd = rectified_uvd(c, p);
  EXPECT_NEAR(uvd.z(), 436.0 * 0.11 / 3.2, 1e-12);
  EXPECT_LT((rectified_point(c, uvd) - p).norm(), 1e-12);
}

}  // namespace
}  // namespace strata::estimator::stereo

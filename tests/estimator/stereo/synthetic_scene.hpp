#pragma once
// Synthetic stereo observations for the stereo tests: known 3-D points seen through a rig, each with
// a random descriptor that both cameras see (with noise), as a detector would report them.
#include <vector>

#include "strata/core/random.hpp"
#include "strata/estimator/stereo/camera_model.hpp"
#include "strata/estimator/stereo/feature_set.hpp"

namespace strata::estimator::stereo::test {

inline constexpr std::size_t kDescriptorSize = 32;

// The EuRoC V1_01 calibration (mav0/cam{0,1}/sensor.yaml, as the dataset README lists it).
inline StereoRig euroc_rig() {
  StereoRig rig;
  rig.cam0 = PinholeRadtan{752, 480, 458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  rig.cam1 = PinholeRadtan{752, 480, 457.587, 456.134, 379.999, 255.238, -0.28368365, 0.07451284, -0.00010473, -3.55590700e-05};
  Mat3 R0, R1;
  R0 << 0.0148655429818, -0.999880929698, 0.00414029679422, 0.999557249008, 0.0149672133247, 0.025715529948,
      -0.0257744366974, 0.00375618835797, 0.999660727178;
  R1 << 0.0125552670891, -0.999755099723, 0.0182237714554, 0.999598781151, 0.0130119051815, 0.0251588363115,
      -0.0253898008918, 0.0179005838253, 0.999517347078;
  rig.T_body_cam0.q = Quat(R0).normalized();
  rig.T_body_cam0.t_m = Vec3(-0.0216401454975, -0.064676986768, 0.00981073058949);
  rig.T_body_cam1.q = Quat(R1).normalized();
  rig.T_body_cam1.t_m = Vec3(-0.0198435579556, 0.0453689425024, 0.00786212447038);
  return rig;
}

inline RigidTransform inverse(const RigidTransform& T) {
  RigidTransform out;
  out.q = T.q.conjugate();
  out.t_m = -(out.q * T.t_m);
  return out;
}

inline RigidTransform compose(const RigidTransform& a, const RigidTransform& b) {
  RigidTransform out;
  out.q = (a.q * b.q).normalized();
  out.t_m = a.q * b.t_m + a.t_m;
  return out;
}

struct ScenePoint {
  Vec3 p_cam0_m;
  std::vector<float> descriptor;
};

// Points spread over cam0's view at depths [min_z, max_z].
inline std::vector<ScenePoint> make_scene(core::Rng& rng, std::size_t count, double min_z, double max_z) {
  std::vector<ScenePoint> points;
  for (std::size_t i = 0; i < count; ++i) {
    const double z = rng.uniform(min_z, max_z);
    ScenePoint p;
    p.p_cam0_m = Vec3(rng.uniform(-0.6, 0.6) * z, rng.uniform(-0.4, 0.4) * z, z);
    for (std::size_t k = 0; k < kDescriptorSize; ++k) p.descriptor.push_back(static_cast<float>(rng.uniform()));
    points.push_back(p);
  }
  return points;
}

// The features of one camera at pose T_cam0_cam (the camera in the cam0 frame of the scene): every
// point in front of it and inside the image, with pixel noise and descriptor noise.
inline void observe(const std::vector<ScenePoint>& scene, const PinholeRadtan& camera, const RigidTransform& T_scene_cam,
                    core::Rng& rng, double pixel_sigma, double descriptor_sigma, FeatureSet& out) {
  out.clear();
  const RigidTransform T_cam_scene = inverse(T_scene_cam);
  std::vector<float> d(kDescriptorSize);
  for (const ScenePoint& p : scene) {
    const Vec3 pc = T_cam_scene.apply(p.p_cam0_m);
    if (pc.z() < 0.1) continue;
    Eigen::Vector2d px = project_distorted(camera, pc);
    if (px.x() < 0 || px.y() < 0 || px.x() > camera.width_px - 1 || px.y() > camera.height_px - 1) continue;
    px += Eigen::Vector2d(rng.normal(0.0, pixel_sigma), rng.normal(0.0, pixel_sigma));
    for (std::size_t k = 0; k < kDescriptorSize; ++k) d[k] = p.descriptor[k] + static_cast<float>(rng.normal(0.0, descriptor_sigma));
    out.add_float(px, d.data(), d.size());
  }
}

}  // namespace strata::estimator::stereo::test

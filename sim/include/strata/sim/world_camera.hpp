#pragma once
// A colour camera that renders a World (its albedo and materials) for the software video source: the
// gimbal camera of the survey flights. A pinhole with Brown–Conrady distortion (k1, k2, k3 radial, p1,
// p2 tangential, the meaning mapper's PinholeCamera gives them: OpenCV's "plumb_bob") at
//   T_world_camera(t) = T_world_body(t + offset) ∘ T_body_gimbal ∘ R_flu_frd ∘ R_gimbal(t) ∘ R_frd_optical,
// where R_gimbal(t) is the gimbal's attitude (its camera's FRD-like frame, x along the optical axis, in
// the body's FRD) from DroneCanGimbalEmulator::truth_at, so frames carry its lag; without a gimbal, a
// fixed attitude. Each pixel is one ray cast (its distorted pixel undistorted by fixed-point
// iteration once, at construction, into a table); shading is Lambert under a sun plus ambient light, then a square-root tone curve into
// packed RGB (RGB3). A ray that meets nothing within max_range_m sees the sky.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "strata/hal/soft/soft_video_source.hpp"
#include "strata/sim/dronecan_gimbal_emulator.hpp"
#include "strata/sim/sensor_mount.hpp"

namespace strata::sim {

struct WorldCameraIntrinsics {
  int width_px = 1920;
  int height_px = 1200;
  double fx = 1500.0, fy = 1500.0, cx = 959.5, cy = 599.5;  // OpenREALM's camera (docs/simulation.md)
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  // Optical-frame point to pixel (pixel centres at integers); false behind the camera.
  bool project(const Eigen::Vector3d& p_camera, double& u_px, double& v_px) const;
  // Pixel to the undistorted normalised ray (x, y, 1).
  Eigen::Vector3d unproject(double u_px, double v_px) const;
};

struct WorldCameraConfig {
  SceneRef scene;               // both set
  SensorMount gimbal_mount;     // the gimbal's pivot and base on the body (base identity: aligned, FLU)
  WorldCameraIntrinsics intrinsics;
  std::uint32_t fps = 2;
  GimbalQuaternion fixed_attitude{0.0, -0.70710678118654752, 0.0, 0.70710678118654752};  // no gimbal: nadir
  double max_range_m = 2000.0;
  Eigen::Vector3d sun_direction_world = Eigen::Vector3d(0.3, -0.4, 0.87);  // towards the sun
  double ambient = 0.35;   // fraction of the light that is not direct sun
  double exposure = 1.6;   // linear gain before the tone curve
};

class WorldCamera final : public hal::soft::VideoEmulator {
 public:
  // gimbal may be null (the fixed attitude); it, the world and the trajectory must outlive the camera.
  WorldCamera(const WorldCameraConfig& config, const DroneCanGimbalEmulator* gimbal);

  hal::VideoFormat format() const override;
  void render(std::span<std::byte> pixels, core::Timestamp capture_time, std::uint64_t sequence) override;

  // Truth: the camera's pose at t and the pixel a world point projects to then.
  Eigen::Isometry3d T_world_camera(core::Timestamp t) const;
  bool project(const Eigen::Vector3d& p_world_m, core::Timestamp t, double& u_px, double& v_px) const;
  const WorldCameraConfig& config() const { return config_; }

 private:
  WorldCameraConfig config_;
  const DroneCanGimbalEmulator* gimbal_;
  Eigen::Vector3d sun_world_;
  std::vector<float> rays_;  // per pixel, row-major: the undistorted normalised x and y
};

}  // namespace strata::sim

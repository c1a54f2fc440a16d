#include "strata/sim/world_camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace strata::sim {

namespace {

using world::Material;

// Linear RGB tint per material (a reflectance of 1 in each channel is white); the hit's albedo scales it.
Eigen::Vector3d tint(Material m) {
  switch (m) {
    case Material::grass: return {0.55, 1.0, 0.35};
    case Material::crop: return {0.45, 1.0, 0.25};
    case Material::bare_soil: return {1.0, 0.72, 0.45};
    case Material::roof_tile: return {1.0, 0.32, 0.22};
    case Material::wall: return {1.0, 0.95, 0.85};
    case Material::foliage: return {0.3, 0.85, 0.25};
    case Material::bark: return {0.8, 0.6, 0.4};
    default: return {1.0, 1.0, 1.0};  // asphalt, markings, targets, grey roofs, unknown
  }
}

std::byte channel(double linear) { return std::byte(static_cast<std::uint8_t>(255.0 * std::sqrt(std::clamp(linear, 0.0, 1.0)) + 0.5)); }

}  // namespace

bool WorldCameraIntrinsics::project(const Eigen::Vector3d& p, double& u_px, double& v_px) const {
  if (!(p.z() > 1e-6)) return false;
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  u_px = fx * xd + cx;
  v_px = fy * yd + cy;
  return true;
}

Eigen::Vector3d WorldCameraIntrinsics::unproject(double u_px, double v_px) const {
  const double xd = (u_px - cx) / fx, yd = (v_px - cy) / fy;
  double x = xd, y = yd;
  // Fixed-point iteration x = (xd − tangential(x, y)) / radial(x, y), as OpenCV undistorts; converges
  // for the mild distortion of a survey lens.
  for (int i = 0; i < 8; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
  return {x, y, 1.0};
}

WorldCamera::WorldCamera(const WorldCameraConfig& config, const DroneCanGimbalEmulator* gimbal)
    : config_(config), gimbal_(gimbal), sun_world_(config.sun_direction_world.normalized()) {
  const WorldCameraIntrinsics& k = config_.intrinsics;
  rays_.resize(2 * static_cast<std::size_t>(std::max(0, k.width_px)) * static_cast<std::size_t>(std::max(0, k.height_px)));
  std::size_t i = 0;
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      const Eigen::Vector3d ray = k.unproject(static_cast<double>(u), static_cast<double>(v));
      rays_[i++] = static_cast<float>(ray.x());
      rays_[i++] = static_cast<float>(ray.y());
    }
  }
}

hal::VideoFormat WorldCamera::format() const {
  return {static_cast<std::uint32_t>(config_.intrinsics.width_px), static_cast<std::uint32_t>(config_.intrinsics.height_px),
          hal::fourcc('R', 'G', 'B', '3'), config_.fps};
}

Eigen::Isometry3d WorldCamera::T_world_camera(core::Timestamp t) const {
  const GimbalQuaternion g = gimbal_ != nullptr ? gimbal_->truth_at(t) : config_.fixed_attitude;
  const Eigen::Matrix3d R_flu_frd = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  // Optical x (right), y (down), z (forward) are the gimbal camera's FRD y, z and x.
  const Eigen::Matrix3d R_frd_optical = (Eigen::Matrix3d() << 0, 0, 1, 1, 0, 0, 0, 1, 0).finished();
  Eigen::Isometry3d T_gimbal_optical = Eigen::Isometry3d::Identity();
  T_gimbal_optical.linear() = R_flu_frd * Eigen::Quaterniond(g.w, g.x, g.y, g.z).normalized().toRotationMatrix() * R_frd_optical;
  return T_world_sensor(*config_.scene.trajectory, config_.gimbal_mount, t.to_seconds()) * T_gimbal_optical;
}

bool WorldCamera::project(const Eigen::Vector3d& p_world_m, core::Timestamp t, double& u_px, double& v_px) const {
  return config_.intrinsics.project(T_world_camera(t).inverse() * p_world_m, u_px, v_px);
}

void WorldCamera::render(std::span<std::byte> pixels, core::Timestamp capture_time, std::uint64_t /*sequence*/) {
  const WorldCameraIntrinsics& k = config_.intrinsics;
  const auto width = static_cast<std::size_t>(k.width_px), height = static_cast<std::size_t>(k.height_px);
  if (pixels.size() < width * height * 3) return;
  if (config_.scene.world == nullptr || config_.scene.trajectory == nullptr) {
    std::fill(pixels.begin(), pixels.end(), std::byte{0});  // no scene: a black frame, never stale data
    return;
  }
  const Eigen::Isometry3d T = T_world_camera(capture_time);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d origin = T.translation();
  const std::array<std::byte, 3> sky{channel(0.28), channel(0.45), channel(0.8)};
  std::byte* out = pixels.data();
  const float* ray = rays_.data();
  for (std::size_t v = 0; v < height; ++v) {
    for (std::size_t u = 0; u < width; ++u, out += 3, ray += 2) {
      const Eigen::Vector3d d =
          (R * Eigen::Vector3d(static_cast<double>(ray[0]), static_cast<double>(ray[1]), 1.0)).normalized();
      const std::optional<world::RayHit> hit = config_.scene.world->raycast(origin, d, config_.max_range_m);
      if (!hit) {
        std::copy(sky.begin(), sky.end(), out);
        continue;
      }
      const double light = config_.ambient + (1.0 - config_.ambient) * std::max(0.0, hit->normal_world.dot(sun_world_));
      const Eigen::Vector3d c = (config_.exposure * light * hit->albedo) * tint(hit->material);
      out[0] = channel(c.x());
      out[1] = channel(c.y());
      out[2] = channel(c.z());
    }
  }
}

}  // namespace strata::sim

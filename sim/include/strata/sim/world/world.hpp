#pragma once
// Seeded 3-D worlds with ground truth, for the range and camera sensor models. Frames: world ENU
// (z up, as trajectory.hpp); cameras use the optical frame (x right, y down, z forward), so
// T_world_camera maps optical-frame points into the world. Everything is built in the constructor;
// raycast and render_depth allocate nothing and give the same bits for the same seed and input.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <span>

#include "strata/core/status.hpp"

namespace strata::sim::world {

// What a surface is made of, for the colour cameras (worlds that do not say leave it unknown: grey).
enum class Material : std::uint8_t {
  unknown, asphalt, marking, grass, crop, bare_soil, target_white, target_black, roof_tile, roof, wall, foliage, bark
};

struct RayHit {
  double range_m = 0.0;                                     // along the unit direction
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitZ();  // unit, facing the free space the ray came from
  double albedo = 0.0;                                      // diffuse reflectance in [0, 1]
  Material material = Material::unknown;
};

// Pinhole camera without distortion; pixel (c, r) looks along ((c - cx)/fx, (r - cy)/fy, 1).
struct PinholeIntrinsics {
  int width_px = 848;
  int height_px = 480;
  double fx_px = 424.0, fy_px = 424.0;
  double cx_px = 423.5, cy_px = 239.5;
};

// Row-major images of width·height values. depth_m is along the optical axis (z), 0 where nothing is
// hit within range (as a depth camera reports no data); albedo may be empty (not rendered).
// A caller that only compares the albedo with a dark limit, dark_albedo_per_m2 · depth² (the D435i
// error model), and ignores it deeper than albedo_max_depth_m may say so: a renderer may then write 1
// instead of the albedo where it knows the surface is at least that bright, or where the pixel is deeper
// than albedo_max_depth_m, so that the comparison comes out as with the albedo. The defaults ask for
// the albedo everywhere; a renderer may always write it.
struct DepthImageView {
  std::span<float> depth_m;
  std::span<float> albedo;
  double dark_albedo_per_m2 = 0.0;
  double albedo_max_depth_m = std::numeric_limits<double>::infinity();
};

class World {
 public:
  virtual ~World() = default;

  // First surface along the ray within max_range_m, or nullopt (nothing in range, or the origin is not
  // in free space).
  virtual std::optional<RayHit> raycast(const Eigen::Vector3d& origin_world_m,
                                        const Eigen::Vector3d& unit_direction_world,
                                        double max_range_m) const = 0;
  // Outside every solid (nominal geometry; relief of a few centimetres is ignored).
  virtual bool inside_free_space(const Eigen::Vector3d& p_world_m) const = 0;
  // Height of the floor or ground under (x, y), or nullopt where the world has none there.
  virtual std::optional<double> ground_height_m(double x_m, double y_m) const = 0;

  // One depth (and optionally albedo) image. The default casts one ray per pixel; worlds with a faster
  // coherent renderer override it. invalid_argument when the image sizes do not match the intrinsics.
  virtual core::Status render_depth(const Eigen::Isometry3d& T_world_camera, const PinholeIntrinsics& intrinsics,
                                    double max_range_m, DepthImageView out) const;

 protected:
  static core::Status check_image(const PinholeIntrinsics& intrinsics, const DepthImageView& out);
};

}  // namespace strata::sim::world

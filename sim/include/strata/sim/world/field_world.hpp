#pragma once
// Rural terrain after the OpenREALM flights (/work/shared/papers/001_*): a rather flat plot of about
// 400 x 300 m with a straight road leading to a junction, surveyed with 27 ground control points.
// World frame: x east, y north, z up; the area spans [0, size_x_m] x [0, size_y_m].
//  * Terrain: a height field on a grid_m lattice (tilt plus seeded Gaussian hills and hollows, a few
//    metres of relief), bilinear between nodes; ground_height_m and the rays see the same surface.
//  * A main road along x and a side road from it to the north edge (albedo only: asphalt, dashed centre
//    line, edge lines); crop parcels with row patterns and grass margins; seeded noise everywhere so a
//    nadir camera sees features.
//  * Buildings: yawed boxes with gable or flat roofs (convex prisms); trees: an ellipsoidal crown on a
//    cylindrical trunk. Found along a ray through a 2-D bucket grid.
//  * Check points: 1 m black-and-white quadrant targets on open ground; the centre is surveyed truth.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "strata/sim/world/value_noise.hpp"
#include "strata/sim/world/world.hpp"

namespace strata::sim::world {

struct FieldLayout {
  double size_x_m = 400.0;
  double size_y_m = 300.0;
  double grid_m = 1.0;     // height-field lattice
  double relief_m = 4.0;   // amplitude scale of the hills
  int building_count = 14;
  int tree_count = 150;
  double road_width_m = 6.0;
  int check_point_count = 27;
};

struct FieldPlane {  // the solid is n . p <= offset
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
};

struct FieldBuilding {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0, length_m = 0.0, width_m = 0.0;  // the ridge runs along the length
  double base_z_m = 0.0, eave_z_m = 0.0, ridge_z_m = 0.0;  // ridge == eave: a flat roof
  double wall_albedo = 0.0, roof_albedo = 0.0;
  FieldPlane planes[7];  // 4 walls, the base, 2 roof planes (world frame)
};

struct FieldTree {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double ground_z_m = 0.0, trunk_radius_m = 0.0;
  double crown_centre_z_m = 0.0, crown_radius_m = 0.0, crown_half_height_m = 0.0;
  double crown_albedo = 0.0;
};

struct CheckPoint {
  int id = 0;
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  // target centre, on the ground
};

class FieldWorld final : public World {
 public:
  static constexpr double kCheckTargetSide_m = 1.0;
  static core::InitResult<std::unique_ptr<FieldWorld>> create(const FieldLayout& layout, std::uint64_t seed);

  std::optional<RayHit> raycast(const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& unit_direction_world,
                                double max_range_m) const override;
  // Above the terrain, inside the area and outside buildings and trees.
  bool inside_free_space(const Eigen::Vector3d& p_world_m) const override;
  // Bare terrain (buildings and trees excluded) inside the area.
  std::optional<double> ground_height_m(double x_m, double y_m) const override;

  // Albedo and material of the terrain's surface at (x, y): roads, markings, targets, parcels (a
  // parcel is green crop or bare soil, chosen from the seeded texture).
  struct GroundSurface {
    double albedo = 0.0;
    Material material = Material::grass;
  };
  GroundSurface ground_surface(double x_m, double y_m) const;
  double ground_albedo(double x_m, double y_m) const { return ground_surface(x_m, y_m).albedo; }

  const FieldLayout& layout() const { return layout_; }
  std::span<const FieldBuilding> buildings() const { return buildings_; }
  std::span<const FieldTree> trees() const { return trees_; }
  std::span<const CheckPoint> check_points() const { return check_points_; }
  double main_road_y_m() const { return main_road_y_m_; }  // centre line of the road along x
  double side_road_x_m() const { return side_road_x_m_; }  // centre line of the road north from it

 private:
  struct Parcel {
    double base_albedo, row_contrast, row_period_m;
    bool rows_along_x;
  };
  struct ObjectHit {
    double t;
    Eigen::Vector3d normal;
    double albedo;
    Material material;
  };
  static constexpr double kBucket_m = 25.0;
  static constexpr double kTargetCell_m = 5.0;
  static constexpr double kParcel_m = 50.0;
  static constexpr std::uint32_t kTreeFlag = 0x80000000u;

  FieldWorld(const FieldLayout& layout, std::uint64_t seed);
  void build_terrain(std::uint64_t seed);
  void place_roads_and_check_points(std::uint64_t seed);
  void place_buildings(std::uint64_t seed);
  void place_trees(std::uint64_t seed);
  void build_buckets();
  void index_check_points();
  bool near_check_point(double x_m, double y_m) const;  // in a kTargetCell_m cell a target touches

  double terrain_height(double x_m, double y_m) const;  // (x, y) inside the area
  bool near_road(double x_m, double y_m, double margin_m) const;
  bool terrain_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_begin, double t_end,
                   ObjectHit& hit) const;
  bool object_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_begin, double t_end,
                  ObjectHit& hit) const;
  bool hit_building(const FieldBuilding& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                    ObjectHit& hit) const;
  bool hit_tree(const FieldTree& tree, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                ObjectHit& hit) const;
  // Parameter interval of the ray inside the area and between z_lo and z_hi (false if none).
  bool clip(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double z_lo, double z_hi, double t_max,
            double& t_begin, double& t_end) const;

  FieldLayout layout_;
  int nodes_x_ = 0, nodes_y_ = 0;
  std::vector<double> heights_m_;  // row-major, y rows
  double terrain_min_m_ = 0.0, terrain_max_m_ = 0.0, objects_top_m_ = 0.0;
  double main_road_y_m_ = 0.0, side_road_x_m_ = 0.0;
  std::vector<Parcel> parcels_;
  int parcels_x_ = 0;
  std::vector<FieldBuilding> buildings_;
  std::vector<FieldTree> trees_;
  std::vector<CheckPoint> check_points_;
  int target_cells_x_ = 0, target_cells_y_ = 0;
  std::vector<std::uint8_t> target_cells_;  // row-major flags, so that most ground lookups skip the targets
  int buckets_x_ = 0, buckets_y_ = 0;
  std::vector<std::uint32_t> bucket_begin_;  // CSR over bucket_items_, buckets row-major
  std::vector<std::uint32_t> bucket_items_;  // building index, or tree index | kTreeFlag
  ValueNoise2d texture_;
};

}  // namespace strata::sim::world

#pragma once
// A coal-mine roadway after the PMC-SLAM experiment (/work/shared/papers/002_*): 200 m long, 3.5 m
// wide, 4 m high, flown from face A to face B, with an arc and a square area on the way. The paper's
// figure of the layout is lost, so the layout is ours: from face A (world origin, heading +x) a straight
// roadway, a left arc, a straight roadway with a square chamber as high as the roadway, to face B.
// Rectangular section, floor at z = 0. Walls, roof and floor carry seeded relief (a displacement along
// the surface normal of at most the stated amplitude, from value noise) and albedo patterns (banded
// coal, dusted roof, floor); the straight roadways have steel support sets (a leg on each wall and a roof
// beam, boxes protruding support_depth_m) every support_spacing_m; the arc and the chamber have none.
//
// Ray casting walks the sequence of cells (straight, arc, chamber), each intersected analytically in its
// own frame (planes; the arc's walls are vertical cylinders); supports are found by arithmetic on the
// station, and relief by one noise lookup at the nominal hit. render_depth finds the camera's cell once
// per frame; from a straight or chamber cell it draws each row in runs of one exit plane (walls, or
// floor or roof) with one division per pixel, and leaves the rest (arc cells, corners, other cells) to
// per-pixel traces. Relief and texture lookups read a padded table of doubles (the same values).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "strata/sim/world/value_noise.hpp"
#include "strata/sim/world/world.hpp"

namespace strata::sim::world {
namespace render_kernel {
struct RunConstants;
}

struct MineGeometry {
  double length_m = 200.0;  // along the centreline, face A to face B
  double width_m = 3.5;
  double height_m = 4.0;
  double straight_a_length_m = 80.0;         // face A to the start of the arc
  double arc_radius_m = 25.0;                // of the centreline
  double arc_turn_rad = 1.5707963267948966;  // a left (counter-clockwise) turn, in (0, pi]
  double chamber_station_m = 160.0;          // centre of the chamber along the centreline, after the arc
  double chamber_side_m = 10.0;              // square
  double wall_relief_m = 0.05;               // relief amplitude of walls, roof and end faces
  double floor_relief_m = 0.02;
  double relief_cell_m = 0.25;  // correlation length of the relief
  double support_spacing_m = 4.0;
  double support_depth_m = 0.15;      // how far a support stands out of the wall and roof
  double support_thickness_m = 0.2;   // along the roadway
};

enum class MineCellKind : std::uint8_t { roadway, arc, chamber };

// One piece of the roadway in its own frame: roadway and chamber cells have x along the centreline
// from the cell's start, y to the left, z up; the arc's frame has its origin at the arc's centre and x
// towards the arc's start, the arc running counter-clockwise from angle 0 to arc_turn_rad.
struct MineCell {
  MineCellKind kind = MineCellKind::roadway;
  double station_begin_m = 0.0, station_end_m = 0.0;
  Eigen::Vector2d origin_world_m = Eigen::Vector2d::Zero();
  double cos_yaw = 1.0, sin_yaw = 0.0;  // the local x axis in the world
  double half_width_m = 0.0;
  // Half-width of the opening into the neighbour at each end (0: a closed face).
  double opening_begin_half_width_m = 0.0, opening_end_half_width_m = 0.0;
  int support_count = 0;
  double first_support_x_m = 0.0;
};

class MineWorld final : public World {
 public:
  static core::InitResult<std::unique_ptr<MineWorld>> create(const MineGeometry& geometry, std::uint64_t seed);

  std::optional<RayHit> raycast(const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& unit_direction_world,
                                double max_range_m) const override;
  bool inside_free_space(const Eigen::Vector3d& p_world_m) const override;
  // The floor (with its relief) inside the roadway's footprint.
  std::optional<double> ground_height_m(double x_m, double y_m) const override;
  core::Status render_depth(const Eigen::Isometry3d& T_world_camera, const PinholeIntrinsics& intrinsics,
                            double max_range_m, DepthImageView out) const override;

  // The width of render_depth's float kernel: the widest this processor runs (eight lanes with AVX2 on
  // x86-64) or the portable four. The images are the same bits either way (the tests compare them).
  enum class RenderLanes : std::uint8_t { widest, four };
  void set_render_lanes(RenderLanes lanes) { render_lanes_ = lanes; }

  const MineGeometry& geometry() const { return geometry_; }
  std::span<const MineCell> cells() const { return cells_; }
  // The centre of the floor (z = 0) at a station in [0, length_m], and the roadway's heading there.
  Eigen::Vector3d centreline_point(double station_m) const;
  double centreline_heading_rad(double station_m) const;
  // Floor-centre points from face A to face B, spacing_m apart (the last one at face B).
  std::vector<Eigen::Vector3d> centreline_waypoints(double spacing_m = 1.0) const;

 private:
  enum class Surface : std::uint8_t { wall, floor, roof, end_face, support };
  enum class ExitKind : std::uint8_t { surface, to_previous, to_next };
  struct CellExit {
    double t = 0.0;
    ExitKind kind = ExitKind::surface;
    Surface surface = Surface::wall;
    Eigen::Vector3d n_out_local = Eigen::Vector3d::Zero();  // nominal normal pointing into the solid
    int support_index = -1;
  };
  struct TraceHit {
    double t = 0.0;  // along the traced direction (relief included)
    std::size_t cell = 0;
    Surface surface = Surface::wall;
    double a_m = 0.0, b_m = 0.0;  // surface coordinates for relief and texture
    Eigen::Vector3d n_out_local = Eigen::Vector3d::Zero(), e_a_local = Eigen::Vector3d::Zero(),
                    e_b_local = Eigen::Vector3d::Zero();
    double relief_slope_a = 0.0, relief_slope_b = 0.0;  // metres of relief per metre along e_a, e_b
    int support_index = -1;
  };

  // render_depth's per-frame state for one cell: the camera in the cell's frame, the ray of the current
  // row's column 0 and its step per column in that frame, and whether the fast path may trace it.
  struct RenderCell {
    Eigen::Vector3d o_local = Eigen::Vector3d::Zero();
    Eigen::Vector3d d_row_local = Eigen::Vector3d::Zero(), d_column_local = Eigen::Vector3d::Zero();
    bool fast = false;
  };
  // The arc's end plane as exit_arc has it (outward normal, and the radial direction in it), once per frame.
  struct ArcEnd {
    double normal_x = 0.0, normal_y = 0.0, radial_x = 0.0, radial_y = 0.0;
  };
  enum class FastTrace : std::uint8_t { hit, miss, fallback };

  MineWorld(const MineGeometry& geometry, std::uint64_t seed);
  void build_cells();

  std::optional<std::size_t> cell_of(const Eigen::Vector3d& p_world_m) const;
  bool inside_support(const MineCell& cell, const Eigen::Vector3d& p_local) const;
  static Eigen::Vector3d to_local(const MineCell& cell, const Eigen::Vector3d& p_world_m);
  static Eigen::Vector3d direction_to_local(const MineCell& cell, const Eigen::Vector3d& d_world);
  static Eigen::Vector3d direction_to_world(const MineCell& cell, const Eigen::Vector3d& d_local);

  CellExit exit_box(const MineCell& cell, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_enter) const;
  CellExit exit_arc(const MineCell& cell, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_enter) const;
  bool support_hit(const MineCell& cell, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                   const Eigen::Vector3d& inv_d, double t_begin, double t_end, CellExit& out) const;
  // Follows the ray (origin in cell `cell`, direction d of length d_norm) up to t_max.
  bool trace(std::size_t cell, const Eigen::Vector3d& o_world, const Eigen::Vector3d& d_world, double d_norm,
             double t_max, TraceHit& hit) const;
  // Surface coordinates and tangents of the hit (surface and n_out_local already set) at p_local.
  void surface_frame(const MineCell& cell, const Eigen::Vector3d& p_local, TraceHit& hit) const;
  double relief_amplitude_m(Surface surface) const;
  void apply_relief(const Eigen::Vector3d& d_local, double d_norm, TraceHit& hit) const;
  // trace() without surface tangents and, in straight and chamber cells, without divisions for the
  // losing planes; fallback when the ray meets a cell with supports whose opening the camera is not in.
  FastTrace trace_fast(std::span<const RenderCell> frame, const ArcEnd& arc_end, std::size_t cell, double column,
                       double max_range_sq_m2, TraceHit& hit) const;
  // One pixel by trace_fast, or by trace() where that declines.
  bool trace_pixel(std::span<const RenderCell> frame, const ArcEnd& arc_end, std::size_t cell,
                   const Eigen::Vector3d& origin_world_m,
                   const Eigen::Vector3d& d_row_world, const Eigen::Vector3d& d_column_world, double column,
                   double max_range_m, TraceHit& hit) const;
  // One image row from a camera in a straight or chamber cell (frame[cell].fast): pixels that meet a wall,
  // the floor, the roof or a support of that cell are finished here; the rest go to trace_pixel.
  void render_row(std::span<const RenderCell> frame, const ArcEnd& arc_end, std::size_t cell,
                  const Eigen::Vector3d& origin_world_m,
                  const Eigen::Vector3d& d_row_world, const Eigen::Vector3d& d_column_world, double max_range_m,
                  const DepthImageView& image, std::span<float> depth_row_m, std::span<float> albedo_row) const;
  // Albedo of each kind of surface at surface coordinates (a, b), for albedo() and render_row: a base
  // plus weighted texture layers, each the noise at (a scale_a + add_a, b scale_b + add_b).
  struct TextureLayer {
    double weight, scale_a, add_a, scale_b, add_b;
  };
  // Coal in bands along the seam (noise stretched along the roadway) with fine speckle.
  static constexpr double kWallAlbedo = 0.14;
  static constexpr TextureLayer kWallLayers[2] = {{0.07, 0.8, 0.0, 6.0, 0.0}, {0.05, 6.0, 100.0, 6.0, 100.0}};
  static constexpr double kRoofAlbedo = 0.32;  // rock-dusted roof
  static constexpr TextureLayer kRoofLayer = {0.10, 3.0, 50.0, 3.0, 0.0};
  static constexpr double kFloorAlbedo = 0.22;
  static constexpr TextureLayer kFloorLayer = {0.08, 2.0, 150.0, 2.0, 0.0};
  // Painted steel, one shade per support set (support_shade), with wear.
  static constexpr double kSupportAlbedo = 0.50, kSupportShadeWeight = 0.15;
  static constexpr TextureLayer kSupportLayer = {0.05, 8.0, 300.0, 8.0, 0.0};
  double layer(const TextureLayer& l, double a_m, double b_m) const {
    return l.weight * texture_.value(a_m * l.scale_a + l.add_a, b_m * l.scale_b + l.add_b);
  }
  double wall_albedo(double a_m, double b_m) const {
    return clamp_unit(kWallAlbedo + layer(kWallLayers[0], a_m, b_m) + layer(kWallLayers[1], a_m, b_m));
  }
  double roof_albedo(double a_m, double b_m) const { return clamp_unit(kRoofAlbedo + layer(kRoofLayer, a_m, b_m)); }
  double floor_albedo(double a_m, double b_m) const { return clamp_unit(kFloorAlbedo + layer(kFloorLayer, a_m, b_m)); }
  double support_shade(double support_index) const { return texture_.value(support_index * 3.7 + 0.5, 200.5); }
  double support_albedo_from_shade(double shade, double a_m, double b_m) const {
    return clamp_unit(kSupportAlbedo + kSupportShadeWeight * shade + layer(kSupportLayer, a_m, b_m));
  }
  static double clamp_unit(double v) { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); }
  double albedo(const TraceHit& hit) const;
  // render_row's per-row constants, and its inner loop over a run of pixels that meet the cell's walls
  // (kWall) or its floor or roof with the signs of the ray's components unchanged (mine_render_row.cpp).
  // render_run hands blocks of pixels to a float kernel (mine_render_kernel.hpp) and redoes in double,
  // by render_pixel, the pixels whose decisions float could get wrong.
  struct RowSetup;
  struct ShadeCache {
    double index = -1.0, shade = 0.0;
  };
  template <bool kWall>
  render_kernel::RunConstants run_constants(const RowSetup& row, bool with_albedo) const;
  template <bool kWall, int kLanes>
  int render_run(const RowSetup& row, int col, std::span<float> depth_row_m, std::span<float> albedo_row) const;
  // One pixel of a run in double; false where the run ends before it.
  template <bool kWall>
  bool render_pixel(const RowSetup& row, int col, ShadeCache& shade, std::span<float> depth_row_m,
                    std::span<float> albedo_row) const;
  Eigen::Vector3d normal_world(const TraceHit& hit) const;

  MineGeometry geometry_;
  double relief_lattice_per_m_;  // 1 / relief_cell_m
  std::vector<MineCell> cells_;
  ValueNoise2d relief_;               // its derivatives tilt the normals
  PaddedValueNoise2d relief_values_;  // the same values, quicker
  PaddedValueNoise2d texture_;
  std::vector<float> support_shades_;  // support_shade of each index, for the float kernel
  RenderLanes render_lanes_ = RenderLanes::widest;
};

}  // namespace strata::sim::world

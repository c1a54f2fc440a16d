#pragma once
// MineWorld::render_run for any kernel width: mine_render_row.cpp instantiates it with four lanes, and
// on x86-64 mine_render_row_avx2.cpp (compiled for AVX2) with eight.
#include <algorithm>
#include <bit>
#include <span>

#include "mine_render_kernel.hpp"
#include "strata/sim/world/mine_world.hpp"

namespace strata::sim::world {

struct MineWorld::RowSetup {
  // The ray of column c is d0 + c dc in the cell's frame, from the camera at o.
  Eigen::Vector3d d0, dc, o;
  // The run's signs (component > 0), and for them the distances from o to the planes ahead: the
  // walls, floor or roof and end faces, and the supports' opening.
  bool x_pos = false, y_pos = false, z_pos = false;
  double gx = 0.0, gy = 0.0, gz = 0.0, g_inner_y = 0.0, g_inner_z = 0.0;
  bool supports = false;
  double inner_hw_m = 0.0, inner_top_m = 0.0;
  double first_support_x_m = 0.0, spacing_m = 0.0, inv_spacing = 0.0, half_thickness_m = 0.0;
  double last_support = 0.0, index_shift = 0.0;
  double station_begin_m = 0.0, lattice_per_m = 0.0, max_range_sq_m2 = 0.0;
  // Where the albedo is needed (render_kernel::RunConstants): from the depths of the wall, roof, floor
  // and supports, to albedo_to_m.
  float albedo_from_m[4] = {}, albedo_to_m = 0.0f;
  // The run's plane: relief amplitude and offset of its b coordinate (surface_frame's).
  double amplitude_m = 0.0, b_offset_m = 0.0;
  int end_col = 0;  // where a component of the ray changes sign (or the row ends)
};

template <bool kWall, int kLanes>
int MineWorld::render_run(const RowSetup& r, int col, std::span<float> depth_row_m, std::span<float> albedo_row) const {
  using Kernel = render_kernel::Kernel<kLanes>;
  const bool with_albedo = !albedo_row.empty();
  // The first pixel in double: where the run ends at once (a row looking into the next cell tries a
  // run at every such pixel) that is all it costs.
  ShadeCache cache;
  if (col >= r.end_col || !render_pixel<kWall>(r, col, cache, depth_row_m, albedo_row)) return col;
  ++col;
  const render_kernel::RunConstants k = run_constants<kWall>(r, with_albedo);
  const auto width = static_cast<int>(depth_row_m.size());
  float depth[kLanes], albedo[kLanes];
  while (col < r.end_col) {
    // A whole block goes straight into the row: lanes past the run's end are drawn again by whatever
    // draws those pixels next.
    const bool whole = col + kLanes <= width;
    const auto i = static_cast<std::size_t>(col);
    const render_kernel::BlockMasks m = Kernel::template run<kWall>(k, col, whole ? &depth_row_m[i] : depth,
                                                           whole ? (with_albedo ? &albedo_row[i] : nullptr) : albedo);
    const int lanes = std::min(kLanes, r.end_col - col);
    if (!whole) {
      for (int lane = 0; lane < lanes; ++lane) {
        depth_row_m[i + static_cast<std::size_t>(lane)] = depth[lane];
        if (with_albedo) albedo_row[i + static_cast<std::size_t>(lane)] = albedo[lane];
      }
    }
    unsigned pending = (m.exact | m.ends) & ((1u << lanes) - 1u);
    while (pending != 0) {
      const int lane = std::countr_zero(pending);
      pending &= pending - 1u;
      if ((m.exact >> lane & 1u) == 0) return col + lane;  // an end
      if (!render_pixel<kWall>(r, col + lane, cache, depth_row_m, albedo_row)) return col + lane;
    }
    col += lanes;
  }
  return col;
}

}  // namespace strata::sim::world

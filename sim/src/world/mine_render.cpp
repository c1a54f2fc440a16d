// MineWorld depth images: the camera's cell is found once per frame and the camera and each row's ray
// are moved into every cell's frame once per row. A camera in a straight or chamber cell has its rows
// drawn by render_row; otherwise each pixel is traced by trace_fast or, where that declines (a cell
// with supports whose opening the camera is not in), by trace().
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "strata/sim/world/mine_world.hpp"

namespace strata::sim::world {

bool MineWorld::trace_pixel(std::span<const RenderCell> frame, const ArcEnd& arc_end, std::size_t cell,
                            const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& d_row_world, const Eigen::Vector3d& d_column_world, double column,
                            double max_range_m, TraceHit& hit) const {
  const FastTrace fast = trace_fast(frame, arc_end, cell, column, max_range_m * max_range_m, hit);
  if (fast != FastTrace::fallback) return fast == FastTrace::hit;
  const Eigen::Vector3d d = d_row_world + column * d_column_world;
  const double d_norm = d.norm();
  return trace(cell, origin_world_m, d, d_norm, max_range_m / d_norm, hit);
}

core::Status MineWorld::render_depth(const Eigen::Isometry3d& T_world_camera, const PinholeIntrinsics& intrinsics,
                                     double max_range_m, DepthImageView out) const {
  if (const core::Status status = check_image(intrinsics, out); !status.ok()) return status;
  const bool with_albedo = !out.albedo.empty();
  const Eigen::Vector3d origin_world_m = T_world_camera.translation();
  const std::optional<std::size_t> cell = cell_of(origin_world_m);
  if (!cell || inside_support(cells_[*cell], to_local(cells_[*cell], origin_world_m))) {
    for (float& v : out.depth_m) v = 0.0f;
    for (float& v : out.albedo) v = 0.0f;
    return core::Status::success();
  }
  // Pixel (c, r) looks along d = d_centre_row + c d_column + (r - cy) d_row, whose optical z is 1, so the trace's
  // parameter is the depth itself.
  const Eigen::Matrix3d R_world_camera = T_world_camera.rotation();
  const Eigen::Vector3d d_column = R_world_camera.col(0) / intrinsics.fx_px;
  const Eigen::Vector3d d_row = R_world_camera.col(1) / intrinsics.fy_px;
  // Rows from the principal point ((r - cy) exactly): a band of rows rendered with cy moved up by its
  // first row gets the same rays, the same bits, as in the whole image.
  const Eigen::Vector3d d_centre_row = R_world_camera.col(2) - intrinsics.cx_px * d_column;

  // The mine has five cells; a larger layout would leave the extra cells to trace().
  std::array<RenderCell, 8> frame_cells;
  const std::size_t cell_count = std::min(cells_.size(), frame_cells.size());
  for (std::size_t i = 0; i < cell_count; ++i) {
    const MineCell& c = cells_[i];
    RenderCell& rc = frame_cells[i];
    rc.o_local = to_local(c, origin_world_m);
    rc.d_column_local = direction_to_local(c, d_column);
    // The fast paths meet supports only after the ray leaves their opening, so the camera must be inside it.
    const bool in_opening = std::abs(rc.o_local.y()) < c.half_width_m - geometry_.support_depth_m &&
                            rc.o_local.z() < geometry_.height_m - geometry_.support_depth_m;
    rc.fast = c.support_count == 0 || in_opening;
  }
  const std::span<const RenderCell> frame(frame_cells.data(), cell_count);
  const bool by_rows = *cell < cell_count && frame[*cell].fast && cells_[*cell].kind != MineCellKind::arc;
  const double turn = geometry_.arc_turn_rad;
  const ArcEnd arc_end{-std::sin(turn), std::cos(turn), std::cos(turn), std::sin(turn)};

  const auto width = static_cast<std::size_t>(intrinsics.width_px);
  TraceHit hit;
  for (int row = 0; row < intrinsics.height_px; ++row) {
    const Eigen::Vector3d d_row_start = d_centre_row + (static_cast<double>(row) - intrinsics.cy_px) * d_row;
    for (std::size_t i = 0; i < cell_count; ++i) frame_cells[i].d_row_local = direction_to_local(cells_[i], d_row_start);
    const std::size_t begin = static_cast<std::size_t>(row) * width;
    const std::span<float> depth_row_m = out.depth_m.subspan(begin, width);
    const std::span<float> albedo_row = with_albedo ? out.albedo.subspan(begin, width) : std::span<float>();
    if (by_rows) {
      render_row(frame, arc_end, *cell, origin_world_m, d_row_start, d_column, max_range_m, out, depth_row_m,
                 albedo_row);
      continue;
    }
    for (std::size_t col = 0; col < width; ++col) {
      const bool found =
          trace_pixel(frame, arc_end, *cell, origin_world_m, d_row_start, d_column, static_cast<double>(col), max_range_m, hit);
      depth_row_m[col] = found ? static_cast<float>(hit.t) : 0.0f;
      if (with_albedo) albedo_row[col] = found ? static_cast<float>(albedo(hit)) : 0.0f;
    }
  }
  return core::Status::success();
}

}  // namespace strata::sim::world

// MineWorld::render_row: the bulk of a depth image from a camera in a straight or chamber cell. Most
// pixels see a wall, the floor, the roof or a support of the camera's own cell. Along a row the ray's
// components change sign at most once each and the plane it leaves the cell by changes a few times,
// so the row is drawn in runs of one exit plane and fixed signs (render_run), whose loop needs no
// selection by sign or surface: one division gives the depth and its relief, and supports are found
// by support_hit's test on the one stretch where the ray can meet them. The other pixels (near a
// corner of the supports' opening, the end faces, the way into the next cell) go to trace_pixel.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mine_render_run.hpp"

namespace strata::sim::world {
namespace {

constexpr double kMinIncidenceCosine = 0.2;  // as apply_relief()

// std::floor and std::ceil of values above -shift, by truncation: x86-64's baseline has no rounding
// instruction and would call libm, and the branch of a fix-up would be unpredictable.
double floor_shifted(double x, double shift) {
  return static_cast<double>(static_cast<std::int64_t>(x + shift)) - shift;
}
double ceil_shifted(double x, double shift) {
  return shift - static_cast<double>(static_cast<std::int64_t>(shift - x));
}

// The first column after col (at most end) where d0 + c dc, as render_run computes it, is on the other
// side of zero (> 0 or not) than at col. The computed value is monotonic in c, so the guess from the
// root needs at most a few steps either way.
int sign_change(double d0, double dc, int col, int end) {
  const auto positive = [&](int c) { return d0 + static_cast<double>(c) * dc > 0.0; };
  if (dc == 0.0) return end;
  const bool at_col = positive(col);
  const double root = -d0 / dc;
  int c = root > static_cast<double>(end) ? end
          : root < static_cast<double>(col + 1) ? col + 1
                                                : static_cast<int>(root) + 1;
  while (c > col + 1 && positive(c - 1) != at_col) --c;
  while (c < end && positive(c) == at_col) ++c;
  return c;
}

}  // namespace

template <bool kWall>
bool MineWorld::render_pixel(const RowSetup& r, int col, ShadeCache& cache, std::span<float> depth_row_m,
                             std::span<float> albedo_row) const {
  const bool with_albedo = !albedo_row.empty();
  const Eigen::Vector3d& o = r.o;
  const double g_w = kWall ? r.gy : r.gz;
  const double min_incidence_sq = kMinIncidenceCosine * kMinIncidenceCosine;
  const auto column = static_cast<double>(col);
  const double dx = r.d0.x() + column * r.dc.x();
  const double dy = r.d0.y() + column * r.dc.y();
  const double dz = r.d0.z() + column * r.dc.z();
  const double ax = std::abs(dx), ay = std::abs(dy), az = std::abs(dz);
  // exit_box's order: the wall unless the floor or roof is strictly nearer (t = g / a).
  if (!(r.gz * ay < r.gy * az) != kWall) return false;
  const double a_w = kWall ? ay : az;
  if (a_w == 0.0 || r.gx * a_w < g_w * ax) return false;
  const double inv_a = 1.0 / a_w;
  const double t_exit = g_w * inv_a;
  const double d_sq = dx * dx + dy * dy + dz * dz;
  bool on_support = false;
  double t_support = 0.0, support_index = 0.0;
  if (r.supports) {
    // Where the ray leaves the supports' opening, on the exit's axis (the floor is met inside the
    // opening unless the ray reaches the legs first); near a corner, where it may leave by the other
    // axis, trace_pixel decides.
    double t_inner;
    bool corner;
    if constexpr (kWall) {
      t_inner = r.g_inner_y * inv_a;
      corner = r.z_pos && o.z() + t_inner * dz >= r.inner_top_m;
    } else {
      t_inner = r.z_pos ? r.g_inner_z * inv_a : t_exit;
      corner = std::abs(o.y() + t_inner * dy) >= r.inner_hw_m;
    }
    if (corner) return false;
    if (t_inner < t_exit) {
      // support_hit's test on the stretch [t_inner, t_exit]: a support at the stretch's start (its
      // inner face), else the next support's near side if the stretch reaches it.
      const double x_exit = o.x() + t_exit * dx;
      const double rel = o.x() + t_inner * dx - r.first_support_x_m;
      const double nearest = std::clamp(floor_shifted(rel * r.inv_spacing + 0.5, r.index_shift), 0.0, r.last_support);
      if (std::abs(rel - nearest * r.spacing_m) <= r.half_thickness_m) {
        on_support = true;
        t_support = t_inner;
        support_index = nearest;
      } else if (dx != 0.0) {
        const double h = r.half_thickness_m;
        const double next = r.x_pos ? std::max(0.0, floor_shifted((rel + h) * r.inv_spacing, r.index_shift) + 1.0)
                                    : std::min(r.last_support, ceil_shifted((rel - h) * r.inv_spacing, r.index_shift) - 1.0);
        const double face_x_m = r.first_support_x_m + next * r.spacing_m + (r.x_pos ? -h : h);
        if (next >= 0.0 && next <= r.last_support && (r.x_pos ? face_x_m <= x_exit : face_x_m >= x_exit)) {
          on_support = true;
          t_support = (face_x_m - o.x()) / dx;
          support_index = next;
        }
      }
    }
  }
  const auto i = static_cast<std::size_t>(col);
  if (on_support) {
    const bool found = t_support * t_support * d_sq <= r.max_range_sq_m2;
    depth_row_m[i] = found ? static_cast<float>(t_support) : 0.0f;
    if (with_albedo) {
      const double station_m = r.station_begin_m + (o.x() + t_support * dx);
      const double b_m = (o.y() + t_support * dy) + (o.z() + t_support * dz);
      if (support_index != cache.index) {  // a run meets a few support sets, pixel after pixel
        cache.index = support_index;
        cache.shade = support_shade(support_index);
      }
      albedo_row[i] = found ? static_cast<float>(support_albedo_from_shade(cache.shade, station_m, b_m)) : 0.0f;
    }
    return true;
  }
  const double station_m = r.station_begin_m + (o.x() + t_exit * dx);
  const double b_m = (kWall ? o.z() + t_exit * dz : o.y() + t_exit * dy) + r.b_offset_m;
  // The plane's outward normal is the axis, so its cosine with d is a_w / |d|.
  const double relief_m = r.amplitude_m * relief_values_.value(station_m * r.lattice_per_m, b_m * r.lattice_per_m);
  double per_incidence = inv_a;
  if (a_w * a_w < min_incidence_sq * d_sq) per_incidence = 1.0 / (kMinIncidenceCosine * std::sqrt(d_sq));
  const double t = t_exit + relief_m * per_incidence;
  // trace() drops a hit whose nominal plane or relief-displaced surface is out of range.
  const bool found = t_exit * t_exit * d_sq <= r.max_range_sq_m2 && t * t * d_sq <= r.max_range_sq_m2;
  depth_row_m[i] = found ? static_cast<float>(t) : 0.0f;
  if (with_albedo) {
    const double albedo = kWall ? wall_albedo(station_m, b_m)
                                : (r.z_pos ? roof_albedo(station_m, b_m) : floor_albedo(station_m, b_m));
    albedo_row[i] = found ? static_cast<float>(albedo) : 0.0f;
  }
  return true;
}

namespace {

// A noise lookup's lattice axis for coordinate (origin_m + offset_m) scale + add: the origin's part in
// double, split into a cell and a fraction.
render_kernel::LatticeAxis lattice_axis(double origin_m, double scale, double add) {
  const double q = origin_m * scale + add;
  const double cell = std::floor(q);
  return {static_cast<std::int32_t>(static_cast<std::int64_t>(cell) & 255), static_cast<float>(q - cell),
          static_cast<float>(scale)};
}

}  // namespace

template <bool kWall>
render_kernel::RunConstants MineWorld::run_constants(const RowSetup& r, bool with_albedo) const {
  render_kernel::RunConstants k;
  for (int i = 0; i < 3; ++i) {
    k.d0[i] = r.d0[i];
    k.dc[i] = r.dc[i];
    k.dc_f[i] = static_cast<float>(r.dc[i]);
  }
  k.gx = static_cast<float>(r.gx);
  k.gy = static_cast<float>(r.gy);
  k.gz = static_cast<float>(r.gz);
  k.g_inner_y = static_cast<float>(r.g_inner_y);
  k.g_inner_z = static_cast<float>(r.g_inner_z);
  k.o_y = static_cast<float>(r.o.y());
  k.inner_hw = static_cast<float>(r.inner_hw_m);
  k.supports = r.supports;
  k.x_pos = r.x_pos;
  k.z_pos = r.z_pos;
  // Support positions from the one nearest the camera, so that float keeps them exact.
  const double rel_m = r.o.x() - r.first_support_x_m;
  const double k0 = std::floor(rel_m * r.inv_spacing + 0.5);
  k.rel0 = static_cast<float>(rel_m - k0 * r.spacing_m);
  k.k0 = static_cast<float>(k0);
  k.last_support = static_cast<float>(r.last_support);
  k.spacing = static_cast<float>(r.spacing_m);
  k.inv_spacing = static_cast<float>(r.inv_spacing);
  k.half_thickness = static_cast<float>(r.half_thickness_m);
  k.inv_max_range_sq = static_cast<float>(1.0 / r.max_range_sq_m2);
  k.amplitude = static_cast<float>(r.amplitude_m);
  // Surface coordinates of the camera's nominal point: station, and b (render_pixel's b_m without t).
  const double a0_m = r.station_begin_m + r.o.x();
  const double b0_m = (kWall ? r.o.z() : r.o.y()) + r.b_offset_m;
  k.relief = {lattice_axis(a0_m, r.lattice_per_m, 0.0), lattice_axis(b0_m, r.lattice_per_m, 0.0)};
  const auto lookup = [&](const TextureLayer& l, double b_origin_m) {
    return render_kernel::Lookup{lattice_axis(a0_m, l.scale_a, l.add_a), lattice_axis(b_origin_m, l.scale_b, l.add_b)};
  };
  const TextureLayer& first = kWall ? kWallLayers[0] : (r.z_pos ? kRoofLayer : kFloorLayer);
  k.texture[0] = lookup(first, b0_m);
  k.albedo_base = static_cast<float>(kWall ? kWallAlbedo : (r.z_pos ? kRoofAlbedo : kFloorAlbedo));
  k.albedo_scale[0] = static_cast<float>(first.weight);
  if constexpr (kWall) {
    k.texture[1] = lookup(kWallLayers[1], b0_m);
    k.albedo_scale[1] = static_cast<float>(kWallLayers[1].weight);
  }
  k.albedo_from_m = kWall ? r.albedo_from_m[0] : r.albedo_from_m[r.z_pos ? 1 : 2];
  k.support_albedo_from_m = r.albedo_from_m[3];
  k.albedo_to_m = r.albedo_to_m;
  k.support_texture = lookup(kSupportLayer, r.o.y() + r.o.z());
  k.support_weight = static_cast<float>(kSupportLayer.weight);
  k.support_base = static_cast<float>(kSupportAlbedo);
  k.support_shade_weight = static_cast<float>(kSupportShadeWeight);
  k.relief_corners = relief_values_.corners();
  k.texture_corners = texture_.corners();
  k.support_shades = support_shades_.data();
  k.with_albedo = with_albedo;
  return k;
}

namespace {

// Eight lanes where the build has the AVX2 kernel (mine_render_row_avx2.cpp) and the processor runs
// it; four otherwise. The results are the same.
#if defined(STRATA_MINE_AVX2_KERNEL)
constexpr int kWideLanes = 8;
bool wide_kernel() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}
#else
constexpr int kWideLanes = 4;
bool wide_kernel() { return false; }
#endif

}  // namespace

#if defined(STRATA_MINE_AVX2_KERNEL)
extern template int MineWorld::render_run<true, 8>(const RowSetup&, int, std::span<float>, std::span<float>) const;
extern template int MineWorld::render_run<false, 8>(const RowSetup&, int, std::span<float>, std::span<float>) const;
#endif

// render_pixel and run_constants for the wide kernel's translation unit too.
template bool MineWorld::render_pixel<true>(const RowSetup&, int, ShadeCache&, std::span<float>, std::span<float>) const;
template bool MineWorld::render_pixel<false>(const RowSetup&, int, ShadeCache&, std::span<float>, std::span<float>) const;
template render_kernel::RunConstants MineWorld::run_constants<true>(const RowSetup&, bool) const;
template render_kernel::RunConstants MineWorld::run_constants<false>(const RowSetup&, bool) const;

void MineWorld::render_row(std::span<const RenderCell> frame, const ArcEnd& arc_end, std::size_t cell_index,
                           const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& d_row_world,
                           const Eigen::Vector3d& d_column_world, double max_range_m, const DepthImageView& image,
                           std::span<float> depth_row_m, std::span<float> albedo_row) const {
  const MineGeometry& g = geometry_;
  const MineCell& cell = cells_[cell_index];
  const RenderCell& rc = frame[cell_index];
  const Eigen::Vector3d& o = rc.o_local;
  const double hw = cell.half_width_m;
  const double inner_hw = hw - g.support_depth_m, inner_top = g.height_m - g.support_depth_m;
  RowSetup r;
  r.d0 = rc.d_row_local;
  r.dc = rc.d_column_local;
  r.o = o;
  r.supports = cell.support_count > 0;
  r.inner_hw_m = inner_hw;
  r.inner_top_m = inner_top;
  r.g_inner_z = inner_top - o.z();
  r.first_support_x_m = cell.first_support_x_m;
  r.spacing_m = g.support_spacing_m;
  r.inv_spacing = 1.0 / g.support_spacing_m;
  r.half_thickness_m = 0.5 * g.support_thickness_m;
  r.last_support = static_cast<double>(cell.support_count - 1);
  // Support indices along the cell lie in [-2, support_count + 1]: shifted by more, they stay positive.
  r.index_shift = static_cast<double>(cell.support_count) + 8.0;
  r.station_begin_m = cell.station_begin_m;
  r.lattice_per_m = relief_lattice_per_m_;
  r.max_range_sq_m2 = max_range_m * max_range_m;
  // Depths between which the albedo is needed (DepthImageView): beyond the depth where the dimmest
  // texture of the wall, roof, floor or supports could fail the dark limit, and not past
  // albedo_max_depth_m; with margins of 0.1 %.
  const double least_albedo[4] = {kWallAlbedo - kWallLayers[0].weight - kWallLayers[1].weight,
                                  kRoofAlbedo - kRoofLayer.weight, kFloorAlbedo - kFloorLayer.weight,
                                  kSupportAlbedo - kSupportShadeWeight - kSupportLayer.weight};
  const double dark = image.dark_albedo_per_m2;
  for (int i = 0; i < 4; ++i) {
    r.albedo_from_m[i] = dark > 0.0 ? static_cast<float>(0.999 * std::sqrt(std::max(0.0, least_albedo[i]) / dark))
                                    : -std::numeric_limits<float>::infinity();
  }
  r.albedo_to_m = static_cast<float>(1.001 * image.albedo_max_depth_m);
  const bool with_albedo = !albedo_row.empty();

  TraceHit hit;
  const auto width = static_cast<int>(depth_row_m.size());
  // Each component is linear in the column, so it changes sign at most once along the row.
  const int flips[3] = {sign_change(r.d0.x(), r.dc.x(), 0, width), sign_change(r.d0.y(), r.dc.y(), 0, width),
                        sign_change(r.d0.z(), r.dc.z(), 0, width)};
  int col = 0;
  while (col < width) {
    const auto column = static_cast<double>(col);
    const Eigen::Vector3d d = r.d0 + column * r.dc;
    r.x_pos = d.x() > 0.0;
    r.y_pos = d.y() > 0.0;
    r.z_pos = d.z() > 0.0;
    r.gy = hw - (r.y_pos ? o.y() : -o.y());
    r.gz = r.z_pos ? g.height_m - o.z() : o.z();
    r.gx = r.x_pos ? cell.station_end_m - cell.station_begin_m - o.x() : o.x();
    r.g_inner_y = inner_hw - (r.y_pos ? o.y() : -o.y());
    r.end_col = width;
    for (const int flip : flips) r.end_col = flip > col ? std::min(r.end_col, flip) : r.end_col;
    const bool wall = !(r.gz * std::abs(d.y()) < r.gy * std::abs(d.z()));
    if (wall) {
      r.amplitude_m = g.wall_relief_m;
      r.b_offset_m = r.y_pos ? 0.0 : 20.0;  // the left wall faces +y
    } else {
      r.amplitude_m = r.z_pos ? g.wall_relief_m : g.floor_relief_m;
      r.b_offset_m = r.z_pos ? 60.0 : 40.0;
    }
    const int end = render_lanes_ == RenderLanes::widest && wide_kernel()
                        ? (wall ? render_run<true, kWideLanes>(r, col, depth_row_m, albedo_row)
                                : render_run<false, kWideLanes>(r, col, depth_row_m, albedo_row))
                        : (wall ? render_run<true, 4>(r, col, depth_row_m, albedo_row)
                                : render_run<false, 4>(r, col, depth_row_m, albedo_row));
    if (end > col) {
      col = end;
      continue;
    }
    const bool found =
        trace_pixel(frame, arc_end, cell_index, origin_world_m, d_row_world, d_column_world, column, max_range_m, hit);
    depth_row_m[static_cast<std::size_t>(col)] = found ? static_cast<float>(hit.t) : 0.0f;
    if (with_albedo) albedo_row[static_cast<std::size_t>(col)] = found ? static_cast<float>(albedo(hit)) : 0.0f;
    ++col;
  }
}

}  // namespace strata::sim::world

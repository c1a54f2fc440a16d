// MineWorld::trace_fast: render_depth's trace through the cells. It gives
// trace()'s result (to rounding) at a fraction of the cost: the nearest exit plane is chosen by
// cross-multiplied distances, so only the winner costs a division; supports are tested on the one
// stretch the ray can meet them (the camera is inside their opening, render_depth checks); relief needs
// only the noise value; the range test compares squares, so no square root per pixel.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "strata/sim/world/mine_world.hpp"

namespace strata::sim::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxCellSteps = 16;           // as trace()
constexpr double kMinIncidenceCosine = 0.2;  // as apply_relief()

// std::floor and std::ceil for values far inside the int64 range; x86-64's baseline (no SSE4.1) would
// call libm for them, which costs more than the rest of a support test.
double floor_fast(double x) {
  const auto i = static_cast<double>(static_cast<std::int64_t>(x));
  return i > x ? i - 1.0 : i;
}
double ceil_fast(double x) {
  const auto i = static_cast<double>(static_cast<std::int64_t>(x));
  return i < x ? i + 1.0 : i;
}

}  // namespace

MineWorld::FastTrace MineWorld::trace_fast(std::span<const RenderCell> frame, const ArcEnd& arc_end,
                                           std::size_t cell_index, double column, double max_range_sq_m2,
                                           TraceHit& hit) const {
  const MineGeometry& g = geometry_;
  double t_enter = 0.0;
  for (int step = 0; step < kMaxCellSteps; ++step) {
    if (cell_index >= frame.size() || !frame[cell_index].fast) return FastTrace::fallback;
    const RenderCell& rc = frame[cell_index];
    const MineCell& cell = cells_[cell_index];
    const Eigen::Vector3d& o = rc.o_local;
    const Eigen::Vector3d d = rc.d_row_local + column * rc.d_column_local;
    const double hw = cell.half_width_m;
    if (cell.kind == MineCellKind::arc) {
      // exit_arc, surface_frame and apply_relief for the arc, without the normal and tangents.
      const double rc_m = g.arc_radius_m, r_outer = rc_m + hw, r_inner = rc_m - hw;
      double t = kInf;
      bool wall = true;
      const double a = d.x() * d.x() + d.y() * d.y();
      if (a > 0.0) {
        const double b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y();
        const double inv_a = 1.0 / a;
        const double disc_outer = b * b - a * (c - r_outer * r_outer);
        if (disc_outer > 0.0) t = (-b + std::sqrt(disc_outer)) * inv_a;
        const double disc_inner = b * b - a * (c - r_inner * r_inner);
        if (disc_inner > 0.0) {
          const double t_inner = (-b - std::sqrt(disc_inner)) * inv_a;
          if (t_inner >= t_enter && t_inner < t) t = t_inner;
        }
      }
      const double gz = d.z() > 0.0 ? g.height_m - o.z() : o.z(), az = std::abs(d.z());
      if (d.z() != 0.0 && gz < t * az) {
        t = gz / az;
        wall = false;
      }
      double t_end = kInf;
      bool crossed_end = false;
      if (d.y() < 0.0) t_end = -o.y() / d.y();
      const double n_end_d = arc_end.normal_x * d.x() + arc_end.normal_y * d.y();
      if (n_end_d > 0.0) {
        const double t_far = -(arc_end.normal_x * o.x() + arc_end.normal_y * o.y()) / n_end_d;
        if (t_far < t_end) {
          t_end = t_far;
          crossed_end = true;
        }
      }
      const double d_sq = d.squaredNorm();
      if (t_end < t) {
        if (t_end * t_end * d_sq > max_range_sq_m2) return FastTrace::miss;
        const double px = o.x() + t_end * d.x(), py = o.y() + t_end * d.y();
        const double radial_m = crossed_end ? arc_end.radial_x * px + arc_end.radial_y * py : px;
        const double opening_m = crossed_end ? cell.opening_end_half_width_m : cell.opening_begin_half_width_m;
        if (!(std::abs(rc_m - radial_m) < opening_m)) return FastTrace::fallback;  // a closed end: trace()'s
        if (crossed_end ? cell_index + 1 >= cells_.size() : cell_index == 0) return FastTrace::miss;
        cell_index = crossed_end ? cell_index + 1 : cell_index - 1;
        t_enter = t_end;
        continue;
      }
      if (!(t * t * d_sq <= max_range_sq_m2)) return FastTrace::miss;
      const Eigen::Vector3d p = o + t * d;
      const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
      const double station_m = cell.station_begin_m + rc_m * std::atan2(p.y(), p.x());
      double incidence, amplitude_m = g.wall_relief_m;
      if (wall) {
        const bool outer = r > rc_m;  // the inner wall is the left one
        hit.surface = Surface::wall;
        hit.a_m = station_m;
        hit.b_m = p.z() + (outer ? 20.0 : 0.0);
        incidence = (outer ? 1.0 : -1.0) * (p.x() * d.x() + p.y() * d.y()) / r;
      } else {
        hit.surface = d.z() > 0.0 ? Surface::roof : Surface::floor;
        hit.a_m = station_m;
        hit.b_m = (rc_m - r) + (d.z() > 0.0 ? 60.0 : 40.0);
        if (d.z() < 0.0) amplitude_m = g.floor_relief_m;
        incidence = az;
      }
      if (amplitude_m != 0.0) {
        const double relief_m = amplitude_m * relief_values_.value(hit.a_m * relief_lattice_per_m_, hit.b_m * relief_lattice_per_m_);
        // max(incidence, 0.2 |d|) with the square root only at grazing incidence.
        const bool steep = incidence >= 0.0 && incidence * incidence >= kMinIncidenceCosine * kMinIncidenceCosine * d_sq;
        t += relief_m / (steep ? incidence : kMinIncidenceCosine * std::sqrt(d_sq));
      }
      if (!(t * t * d_sq <= max_range_sq_m2)) return FastTrace::miss;
      hit.t = t;
      hit.cell = cell_index;
      hit.support_index = -1;
      return FastTrace::hit;
    }
    const double ax = std::abs(d.x()), ay = std::abs(d.y()), az = std::abs(d.z());
    // Distance from the origin to the plane ahead on each axis; >= 0 because the ray is in the cell.
    const double gy = hw - (d.y() > 0.0 ? o.y() : -o.y());
    const double gz = d.z() > 0.0 ? g.height_m - o.z() : o.z();
    const double gx = d.x() > 0.0 ? cell.station_end_m - cell.station_begin_m - o.x() : o.x();
    // Nearest plane, as exit_box's order and strict comparisons: t = g / a, compared as g1 a2 < g2 a1.
    int axis = -1;
    double g_w = 1.0, a_w = 0.0;
    if (d.y() != 0.0) {
      axis = 1;
      g_w = gy;
      a_w = ay;
    }
    if (d.z() != 0.0 && gz * a_w < g_w * az) {
      axis = 2;
      g_w = gz;
      a_w = az;
    }
    if (d.x() != 0.0 && gx * a_w < g_w * ax) {
      axis = 0;
      g_w = gx;
      a_w = ax;
    }
    if (axis < 0) return FastTrace::miss;
    const double inv_a = 1.0 / a_w;
    const double t_exit = g_w * inv_a;
    const double d_sq = d.squaredNorm();

    if (cell.support_count > 0) {
      // The ray leaves the supports' opening through the nearer of its side ahead and (going up) its top.
      const double inner_hw = hw - g.support_depth_m, inner_top = g.height_m - g.support_depth_m;
      int inner_axis = -1;
      double g_i = 1.0, a_i = 0.0;
      if (d.y() != 0.0) {
        inner_axis = 1;
        g_i = inner_hw - (d.y() > 0.0 ? o.y() : -o.y());
        a_i = ay;
      }
      if (d.z() > 0.0 && (inner_top - o.z()) * a_i < g_i * az) {
        inner_axis = 2;
        g_i = inner_top - o.z();
        a_i = az;
      }
      const double t_inner = inner_axis < 0 ? kInf : g_i * (inner_axis == axis ? inv_a : 1.0 / a_i);
      const double t_a = std::max(t_inner, t_enter);
      if (t_inner < t_exit && t_a < t_exit) {
        const double half_thickness = 0.5 * g.support_thickness_m;
        const double spacing = g.support_spacing_m, inv_spacing = 1.0 / spacing;
        const double last = static_cast<double>(cell.support_count - 1);
        const double rel = o.x() + t_a * d.x() - cell.first_support_x_m;
        const double nearest = std::clamp(floor_fast(rel * inv_spacing + 0.5), 0.0, last);
        double t_support = kInf, index = 0.0;
        if (std::abs(rel - nearest * spacing) <= half_thickness) {
          t_support = t_a;
          index = nearest;
        } else if (d.x() != 0.0) {
          const double k = d.x() > 0.0 ? std::max(0.0, floor_fast((rel + half_thickness) * inv_spacing) + 1.0)
                                       : std::min(last, ceil_fast((rel - half_thickness) * inv_spacing) - 1.0);
          const double face_x = d.x() > 0.0 ? -half_thickness : half_thickness;
          if (k >= 0.0 && k <= last) {
            const double t_face = (cell.first_support_x_m + k * spacing + face_x - o.x()) * (1.0 / d.x());
            if (t_face <= t_exit) {
              t_support = t_face;
              index = k;
            }
          }
        }
        if (t_support < kInf) {
          if (t_support * t_support * d_sq > max_range_sq_m2) return FastTrace::miss;
          const Eigen::Vector3d p = o + t_support * d;
          hit.t = t_support;
          hit.cell = cell_index;
          hit.surface = Surface::support;
          hit.support_index = static_cast<int>(index);
          hit.a_m = cell.station_begin_m + p.x();
          hit.b_m = p.y() + p.z();
          return FastTrace::hit;
        }
      }
    }
    if (t_exit * t_exit * d_sq > max_range_sq_m2) return FastTrace::miss;

    const Eigen::Vector3d p = o + t_exit * d;
    const double station_m = cell.station_begin_m + p.x();
    double amplitude_m = g.wall_relief_m;
    switch (axis) {
      case 1:
        hit.surface = Surface::wall;
        hit.a_m = station_m;
        hit.b_m = p.z() + (d.y() > 0.0 ? 0.0 : 20.0);  // the left wall faces +y
        break;
      case 2:
        hit.surface = d.z() > 0.0 ? Surface::roof : Surface::floor;
        hit.a_m = station_m;
        hit.b_m = p.y() + (d.z() > 0.0 ? 60.0 : 40.0);
        if (d.z() < 0.0) amplitude_m = g.floor_relief_m;
        break;
      default: {
        const bool forward = d.x() > 0.0;
        if (std::abs(p.y()) < (forward ? cell.opening_end_half_width_m : cell.opening_begin_half_width_m)) {
          if (forward ? cell_index + 1 >= cells_.size() : cell_index == 0) return FastTrace::miss;
          cell_index = forward ? cell_index + 1 : cell_index - 1;
          t_enter = t_exit;
          continue;
        }
        hit.surface = Surface::end_face;
        hit.a_m = p.y() + 80.0 + station_m;
        hit.b_m = p.z();
        break;
      }
    }
    double t = t_exit;
    if (amplitude_m != 0.0) {
      // The exit plane's outward normal is the axis, so its cosine with d is a_w.
      const double relief_m = amplitude_m * relief_values_.value(hit.a_m * relief_lattice_per_m_, hit.b_m * relief_lattice_per_m_);
      const double min_incidence_sq = kMinIncidenceCosine * kMinIncidenceCosine * d_sq;
      t += a_w * a_w >= min_incidence_sq ? relief_m * inv_a : relief_m / (kMinIncidenceCosine * std::sqrt(d_sq));
    }
    if (t * t * d_sq > max_range_sq_m2) return FastTrace::miss;
    hit.t = t;
    hit.cell = cell_index;
    hit.support_index = -1;
    return FastTrace::hit;
  }
  return FastTrace::miss;
}

}  // namespace strata::sim::world

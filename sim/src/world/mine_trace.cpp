// MineWorld ray casting: exits of straight and arc cells, supports, relief and texture at the hit.
#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/sim/world/mine_world.hpp"

namespace strata::sim::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A ray crosses at most a handful of cells before it meets a wall; the cap only guards numerical corners.
constexpr int kMaxCellSteps = 16;
// Relief is applied as a plane offset at the nominal hit; at grazing incidence the offset along the ray
// is capped as if the ray met the surface at about 11.5 degrees.
constexpr double kMinIncidenceCosine = 0.2;

}  // namespace

MineWorld::CellExit MineWorld::exit_box(const MineCell& cell, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                        double t_enter) const {
  // Reciprocals shared with support_hit: a division costs as much as the rest of a plane test.
  const Eigen::Vector3d inv_d(d.x() != 0.0 ? 1.0 / d.x() : 0.0, d.y() != 0.0 ? 1.0 / d.y() : 0.0,
                              d.z() != 0.0 ? 1.0 / d.z() : 0.0);
  CellExit out;
  out.t = kInf;
  const double hw = cell.half_width_m;
  if (d.y() > 0.0) {
    out.t = (hw - o.y()) * inv_d.y();
    out.n_out_local = Eigen::Vector3d(0.0, 1.0, 0.0);
  } else if (d.y() < 0.0) {
    out.t = (-hw - o.y()) * inv_d.y();
    out.n_out_local = Eigen::Vector3d(0.0, -1.0, 0.0);
  }
  if (d.z() != 0.0) {
    const bool up = d.z() > 0.0;
    const double t_z = ((up ? geometry_.height_m : 0.0) - o.z()) * inv_d.z();
    if (t_z < out.t) {
      out.t = t_z;
      out.surface = up ? Surface::roof : Surface::floor;
      out.n_out_local = Eigen::Vector3d(0.0, 0.0, up ? 1.0 : -1.0);
    }
  }
  if (d.x() != 0.0) {
    const bool forward = d.x() > 0.0;
    const double t_x = ((forward ? cell.station_end_m - cell.station_begin_m : 0.0) - o.x()) * inv_d.x();
    if (t_x < out.t) {
      out.t = t_x;
      const double opening_m = forward ? cell.opening_end_half_width_m : cell.opening_begin_half_width_m;
      if (std::abs(o.y() + t_x * d.y()) < opening_m) {
        out.kind = forward ? ExitKind::to_next : ExitKind::to_previous;
      } else {
        out.surface = Surface::end_face;
        out.n_out_local = Eigen::Vector3d(forward ? 1.0 : -1.0, 0.0, 0.0);
      }
    }
  }
  if (cell.support_count > 0) support_hit(cell, o, d, inv_d, t_enter, out.t, out);
  return out;
}

// The ray meets a support only where it runs outside the supports' inner opening (|y| < hw - depth,
// z < height - depth): before it enters that prism or after it leaves it. On such a stretch the first
// support is found from the station where the stretch begins.
bool MineWorld::support_hit(const MineCell& cell, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                            const Eigen::Vector3d& inv_d, double t_begin, double t_end, CellExit& out) const {
  const MineGeometry& g = geometry_;
  const double inner_hw = cell.half_width_m - g.support_depth_m;
  const double inner_top = g.height_m - g.support_depth_m;
  double inner_lo = -kInf, inner_hi = kInf;
  Eigen::Vector3d n_inner_exit = Eigen::Vector3d::Zero();
  bool inner_empty = false;
  if (d.y() != 0.0) {
    const double t1 = (-inner_hw - o.y()) * inv_d.y(), t2 = (inner_hw - o.y()) * inv_d.y();
    inner_lo = std::min(t1, t2);
    inner_hi = std::max(t1, t2);
    n_inner_exit = Eigen::Vector3d(0.0, d.y() > 0.0 ? 1.0 : -1.0, 0.0);
  } else if (std::abs(o.y()) >= inner_hw) {
    inner_empty = true;
  }
  if (d.z() != 0.0) {
    const double t_top = (inner_top - o.z()) * inv_d.z();
    if (d.z() > 0.0 && t_top < inner_hi) {
      inner_hi = t_top;
      n_inner_exit = Eigen::Vector3d(0.0, 0.0, 1.0);
    } else if (d.z() < 0.0) {
      inner_lo = std::max(inner_lo, t_top);
    }
  } else if (o.z() >= inner_top) {
    inner_empty = true;
  }
  inner_empty = inner_empty || inner_lo >= inner_hi;

  // Stretches outside the prism, in ray order; the normal is the face the ray crosses to start one.
  struct Stretch {
    double t_a, t_b;
    Eigen::Vector3d n_entry;
  };
  Stretch stretches[2];
  int count = 0;
  const Eigen::Vector3d n_along(d.x() > 0.0 ? 1.0 : -1.0, 0.0, 0.0);
  if (inner_empty) {
    stretches[count++] = {t_begin, t_end, n_along};
  } else {
    if (inner_lo > t_begin) stretches[count++] = {t_begin, std::min(inner_lo, t_end), n_along};
    if (inner_hi < t_end) stretches[count++] = {std::max(inner_hi, t_begin), t_end, n_inner_exit};
  }

  const double half_thickness = 0.5 * g.support_thickness_m;
  const double spacing = g.support_spacing_m, inv_spacing = 1.0 / spacing;
  for (int i = 0; i < count; ++i) {
    const Stretch& s = stretches[i];
    if (!(s.t_a < s.t_b)) continue;
    const double x_a = o.x() + s.t_a * d.x();
    const double rel = x_a - cell.first_support_x_m;
    const double nearest = std::clamp(std::floor(rel * inv_spacing + 0.5), 0.0, static_cast<double>(cell.support_count - 1));
    if (std::abs(rel - nearest * spacing) <= half_thickness) {
      out = {s.t_a, ExitKind::surface, Surface::support, s.n_entry, static_cast<int>(nearest)};
      return true;
    }
    if (d.x() == 0.0) continue;
    double k, face_x;
    if (d.x() > 0.0) {
      k = std::max(0.0, std::floor((rel + half_thickness) * inv_spacing) + 1.0);
      face_x = -half_thickness;
    } else {
      k = std::min(static_cast<double>(cell.support_count - 1), std::ceil((rel - half_thickness) * inv_spacing) - 1.0);
      face_x = half_thickness;
    }
    if (k < 0.0 || k >= static_cast<double>(cell.support_count)) continue;
    const double t_face = (cell.first_support_x_m + k * spacing + face_x - o.x()) * inv_d.x();
    if (t_face <= s.t_b) {
      out = {t_face, ExitKind::surface, Surface::support, n_along, static_cast<int>(k)};
      return true;
    }
  }
  return false;
}

// Arc cell: the walls are vertical cylinders about the local origin. The cell is the wedge between the
// start and end radial planes (convex for a turn up to pi), inside the outer cylinder and outside the
// inner one, so its exit is the nearest of the floor or roof, the outer wall's far root, the inner wall's
// near root and the end planes.
MineWorld::CellExit MineWorld::exit_arc(const MineCell& cell, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                        double t_enter) const {
  CellExit out;
  out.t = kInf;
  out.surface = Surface::wall;
  const double rc = geometry_.arc_radius_m, hw = cell.half_width_m;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0.0) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y();
    const double r_outer = rc + hw, r_inner = rc - hw;
    const double disc_outer = b * b - a * (c - r_outer * r_outer);
    if (disc_outer > 0.0) out.t = (-b + std::sqrt(disc_outer)) / a;
    const double disc_inner = b * b - a * (c - r_inner * r_inner);
    if (disc_inner > 0.0) {
      const double t_inner = (-b - std::sqrt(disc_inner)) / a;
      if (t_inner >= t_enter && t_inner < out.t) out.t = t_inner;
    }
  }
  if (d.z() != 0.0) {
    const bool up = d.z() > 0.0;
    const double t_z = ((up ? geometry_.height_m : 0.0) - o.z()) / d.z();
    if (t_z < out.t) {
      out.t = t_z;
      out.surface = up ? Surface::roof : Surface::floor;
      out.n_out_local = Eigen::Vector3d(0.0, 0.0, up ? 1.0 : -1.0);
    }
  }
  // Start plane y = 0 (outward -y); end plane through the centre at angle turn (outward n_end).
  bool crossed_end = false;
  double t_end_plane = kInf;
  const double turn = geometry_.arc_turn_rad;
  const double n_end_x = -std::sin(turn), n_end_y = std::cos(turn);
  const double n_end_d = n_end_x * d.x() + n_end_y * d.y();
  if (d.y() < 0.0) t_end_plane = -o.y() / d.y();
  if (n_end_d > 0.0) {
    const double t_far = -(n_end_x * o.x() + n_end_y * o.y()) / n_end_d;
    if (t_far < t_end_plane) {
      t_end_plane = t_far;
      crossed_end = true;
    }
  }
  if (t_end_plane < out.t) {
    out.t = t_end_plane;
    const double px = o.x() + t_end_plane * d.x(), py = o.y() + t_end_plane * d.y();
    // Distance from the centre along the plane's radial line gives the lateral offset from the centreline.
    const double radial_m = crossed_end ? std::cos(turn) * px + std::sin(turn) * py : px;
    const double opening_m = crossed_end ? cell.opening_end_half_width_m : cell.opening_begin_half_width_m;
    if (std::abs(rc - radial_m) < opening_m) {
      out.kind = crossed_end ? ExitKind::to_next : ExitKind::to_previous;
    } else {
      out.surface = Surface::end_face;
      out.n_out_local = crossed_end ? Eigen::Vector3d(n_end_x, n_end_y, 0.0) : Eigen::Vector3d(0.0, -1.0, 0.0);
    }
  } else if (out.surface == Surface::wall) {
    const double px = o.x() + out.t * d.x(), py = o.y() + out.t * d.y();
    const double r = std::sqrt(px * px + py * py);  // not std::hypot: several times slower here
    const double outward = r > rc ? 1.0 : -1.0;  // outer wall: radial; inner wall: towards the centre
    out.n_out_local = Eigen::Vector3d(outward * px / r, outward * py / r, 0.0);
  }
  return out;
}

void MineWorld::surface_frame(const MineCell& cell, const Eigen::Vector3d& p, TraceHit& hit) const {
  // Lattice offsets (metres) keep the surfaces' relief independent; left and right walls, floor and roof
  // continue across cell joints because the coordinates do.
  double station_m, lateral_m;
  Eigen::Vector3d along, left;
  if (cell.kind == MineCellKind::arc) {
    const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
    station_m = cell.station_begin_m + geometry_.arc_radius_m * std::atan2(p.y(), p.x());
    lateral_m = geometry_.arc_radius_m - r;
    const double inv_r = 1.0 / r;
    along = Eigen::Vector3d(-p.y() * inv_r, p.x() * inv_r, 0.0);
    left = Eigen::Vector3d(-p.x() * inv_r, -p.y() * inv_r, 0.0);
  } else {
    station_m = cell.station_begin_m + p.x();
    lateral_m = p.y();
    along = Eigen::Vector3d::UnitX();
    left = Eigen::Vector3d::UnitY();
  }
  switch (hit.surface) {
    case Surface::wall: {
      const bool left_wall = hit.n_out_local.dot(left) > 0.0;
      hit.a_m = station_m;
      hit.b_m = p.z() + (left_wall ? 0.0 : 20.0);
      hit.e_a_local = along;
      hit.e_b_local = Eigen::Vector3d::UnitZ();
      break;
    }
    case Surface::floor:
    case Surface::roof:
      hit.a_m = station_m;
      hit.b_m = lateral_m + (hit.surface == Surface::floor ? 40.0 : 60.0);
      hit.e_a_local = along;
      hit.e_b_local = left;
      break;
    case Surface::end_face:
      hit.a_m = lateral_m + 80.0 + station_m;
      hit.b_m = p.z();
      hit.e_a_local = left;
      hit.e_b_local = Eigen::Vector3d::UnitZ();
      break;
    case Surface::support:
      hit.a_m = station_m;
      hit.b_m = lateral_m + p.z();
      hit.e_a_local = along;
      hit.e_b_local = Eigen::Vector3d::UnitZ();
      break;
  }
}

double MineWorld::relief_amplitude_m(Surface surface) const {
  switch (surface) {
    case Surface::floor:
      return geometry_.floor_relief_m;
    case Surface::support:
      return 0.0;
    case Surface::wall:
    case Surface::roof:
    case Surface::end_face:
      break;
  }
  return geometry_.wall_relief_m;
}

// The surface lies relief r further along its outward normal than the nominal plane; the hit moves to
// that offset plane. One noise lookup at the nominal hit, no iteration.
void MineWorld::apply_relief(const Eigen::Vector3d& d_local, double d_norm, TraceHit& hit) const {
  const double amplitude_m = relief_amplitude_m(hit.surface);
  if (amplitude_m == 0.0) return;
  const NoiseSample n = relief_.sample(hit.a_m * relief_lattice_per_m_, hit.b_m * relief_lattice_per_m_);
  const double incidence = std::max(hit.n_out_local.dot(d_local), kMinIncidenceCosine * d_norm);
  hit.t += amplitude_m * n.value / incidence;
  hit.relief_slope_a = amplitude_m * n.d_da * relief_lattice_per_m_;
  hit.relief_slope_b = amplitude_m * n.d_db * relief_lattice_per_m_;
}

bool MineWorld::trace(std::size_t cell_index, const Eigen::Vector3d& o_world, const Eigen::Vector3d& d_world,
                      double d_norm, double t_max, TraceHit& hit) const {
  double t_enter = 0.0;
  for (int step = 0; step < kMaxCellSteps; ++step) {
    const MineCell& cell = cells_[cell_index];
    const Eigen::Vector3d o = to_local(cell, o_world);
    const Eigen::Vector3d d = direction_to_local(cell, d_world);
    const CellExit out = cell.kind == MineCellKind::arc ? exit_arc(cell, o, d, t_enter) : exit_box(cell, o, d, t_enter);
    if (!(out.t <= t_max)) return false;
    if (out.kind == ExitKind::to_next) {
      if (cell_index + 1 >= cells_.size()) return false;
      ++cell_index;
      t_enter = out.t;
      continue;
    }
    if (out.kind == ExitKind::to_previous) {
      if (cell_index == 0) return false;
      --cell_index;
      t_enter = out.t;
      continue;
    }
    hit.t = out.t;
    hit.cell = cell_index;
    hit.surface = out.surface;
    hit.n_out_local = out.n_out_local;
    hit.support_index = out.support_index;
    hit.relief_slope_a = hit.relief_slope_b = 0.0;
    surface_frame(cell, o + out.t * d, hit);
    apply_relief(d, d_norm, hit);
    return hit.t <= t_max;
  }
  return false;
}

double MineWorld::albedo(const TraceHit& hit) const {
  switch (hit.surface) {
    case Surface::wall:
    case Surface::end_face:
      return wall_albedo(hit.a_m, hit.b_m);
    case Surface::roof:
      return roof_albedo(hit.a_m, hit.b_m);
    case Surface::floor:
      return floor_albedo(hit.a_m, hit.b_m);
    case Surface::support:
      break;
  }
  return support_albedo_from_shade(support_shade(static_cast<double>(hit.support_index)), hit.a_m, hit.b_m);
}

Eigen::Vector3d MineWorld::normal_world(const TraceHit& hit) const {
  // Tilting the face by the relief slopes: the surface a e_a + b e_b + r(a, b) n has the normal
  // n - r_a e_a - r_b e_b; the free-space side is its negative.
  const Eigen::Vector3d n_local =
      -hit.n_out_local + hit.relief_slope_a * hit.e_a_local + hit.relief_slope_b * hit.e_b_local;
  return direction_to_world(cells_[hit.cell], n_local).normalized();
}

std::optional<RayHit> MineWorld::raycast(const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& unit_direction_world,
                                         double max_range_m) const {
  const std::optional<std::size_t> cell = cell_of(origin_world_m);
  if (!cell || inside_support(cells_[*cell], to_local(cells_[*cell], origin_world_m))) return std::nullopt;
  TraceHit hit;
  if (!trace(*cell, origin_world_m, unit_direction_world, 1.0, max_range_m, hit)) return std::nullopt;
  return RayHit{hit.t, normal_world(hit), albedo(hit), Material::unknown};
}

}  // namespace strata::sim::world

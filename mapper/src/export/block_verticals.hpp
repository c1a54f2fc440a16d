#pragma once
// The verticals (ellipsoid normals) through the pixel centres of one block of a resampled export, in
// the map frame. The point at ellipsoidal height h on the vertical through (lat, lon) is exactly
// base + h * up: LocalCartesian is ECEF rotated and shifted, and ECEF is linear in h along the normal.
// base and up are smooth functions of the pixel position (UTM or Web Mercator), so they are computed
// exactly (GeographicLib) at nodes at most kMaxNodeSpacing_m apart and interpolated bilinearly
// between. The error is at most spacing^2 / 8 times their second derivatives, which are a few times
// 1 / R (R the Earth's radius: the map frame's drop d^2 / 2R, the meridian convergence's change
// across the block): under 0.05 mm for 25.6 m (tests/mapper/block_verticals_test.cpp measures it
// against the exact per-pixel transform). That replaces a UTM or Mercator inverse and a
// LocalCartesian forward and reverse per pixel and iteration, which were 80 % of an export's time.
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "map_projection.hpp"

namespace strata::mapper::exporting {

struct Vertical {
  std::array<double, 3> base_m{};  // the map-frame point at ellipsoidal height 0
  std::array<double, 3> up{};      // the unit normal, map frame
};

// The exact vertical through (latitude, longitude).
inline Vertical vertical_at(const MapProjection& projection, double latitude_deg, double longitude_deg) {
  Vertical v;
  projection.enu_vertical(latitude_deg, longitude_deg, v.base_m, v.up);
  return v;
}

inline constexpr double kMaxNodeSpacing_m = 25.6;

class BlockVerticals {
 public:
  // The node spacing for pixels of pixel_m in a block of span_px (a power of two): the largest power
  // of two dividing span_px whose pixels span at most kMaxNodeSpacing_m (at least 1 px).
  static int node_step_px(double pixel_m, int span_px) {
    int step = span_px;
    while (step > 1 && step * pixel_m > kMaxNodeSpacing_m) step /= 2;
    return step;
  }

  // geodetic(col, row, lat, lon): the exact latitude and longitude of the block's pixel centre
  // (col, row), columns right and rows down, called for col, row in {0, step, ..., span}.
  template <typename Geodetic>
  BlockVerticals(const MapProjection& projection, int span_px, int step_px, Geodetic&& geodetic)
      : step_px_(step_px), nodes_per_side_(span_px / step_px + 1), inv_step_(1.0 / step_px) {
    nodes_.resize(static_cast<std::size_t>(nodes_per_side_ * nodes_per_side_));
    for (int r = 0; r < nodes_per_side_; ++r) {
      for (int c = 0; c < nodes_per_side_; ++c) {
        double lat = 0.0, lon = 0.0;
        geodetic(c * step_px, r * step_px, lat, lon);
        nodes_[static_cast<std::size_t>(r * nodes_per_side_ + c)] = vertical_at(projection, lat, lon);
      }
    }
  }

  // The vertical through pixel (col, pixel_row) of the block, 0 <= col, pixel_row <= span.
  Vertical at(int col, int pixel_row) const {
    const int last = nodes_per_side_ - 2;
    const int nc = std::min(col / step_px_, last), nr = std::min(pixel_row / step_px_, last);
    const double u = (col - nc * step_px_) * inv_step_, v = (pixel_row - nr * step_px_) * inv_step_;
    return lerp(lerp(node(nc, nr), node(nc, nr + 1), v), lerp(node(nc + 1, nr), node(nc + 1, nr + 1), v), u);
  }

  // The verticals of row pixel_row, columns 0 .. out.size() - 1 (at most span + 1): the same values
  // as at(), for a few multiply-adds a pixel.
  void row(int pixel_row, std::span<Vertical> out) const {
    const int nr = std::min(pixel_row / step_px_, nodes_per_side_ - 2);
    const double v = (pixel_row - nr * step_px_) * inv_step_;
    Vertical left = lerp(node(0, nr), node(0, nr + 1), v);
    for (int nc = 0; nc + 1 < nodes_per_side_; ++nc) {
      const Vertical right = lerp(node(nc + 1, nr), node(nc + 1, nr + 1), v);
      const int first = nc * step_px_, end = std::min(static_cast<int>(out.size()), nc + 1 == nodes_per_side_ - 1 ? first + step_px_ + 1 : first + step_px_);
      // Stepped by additions: 256 steps add a rounding error of 1e-11 m.
      Vertical step;
      for (std::size_t k = 0; k < 3; ++k) {
        step.base_m[k] = (right.base_m[k] - left.base_m[k]) * inv_step_;
        step.up[k] = (right.up[k] - left.up[k]) * inv_step_;
      }
      Vertical at_col = left;
      for (int col = first; col < end; ++col) {
        out[static_cast<std::size_t>(col)] = at_col;
        for (std::size_t k = 0; k < 3; ++k) {
          at_col.base_m[k] += step.base_m[k];
          at_col.up[k] += step.up[k];
        }
      }
      left = right;
    }
  }

 private:
  const Vertical& node(int c, int r) const { return nodes_[static_cast<std::size_t>(r * nodes_per_side_ + c)]; }
  static Vertical lerp(const Vertical& a, const Vertical& b, double t) {
    Vertical out;
    for (std::size_t k = 0; k < 3; ++k) {
      out.base_m[k] = a.base_m[k] + t * (b.base_m[k] - a.base_m[k]);
      out.up[k] = a.up[k] + t * (b.up[k] - a.up[k]);
    }
    return out;
  }

  int step_px_, nodes_per_side_;
  double inv_step_;
  std::vector<Vertical> nodes_;  // row-major, (span / step + 1)^2
};

}  // namespace strata::mapper::exporting

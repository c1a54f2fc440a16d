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

  // The vertical through pixel (col, row) of the block, 0 <= col, row <= span.
  Vertical at(int col, int row) const {
    const int last = nodes_per_side_ - 2;
    const int nc = std::min(col / step_px_, last), nr = std::min(row / step_px_, last);
    const double u = (col - nc * step_px_) * inv_step_, v = (row - nr * step_px_) * inv_step_;
    const double w[4] = {(1.0 - u) * (1.0 - v), u * (1.0 - v), (1.0 - u) * v, u * v};
    const Vertical* n[4] = {&node(nc, nr), &node(nc + 1, nr), &node(nc, nr + 1), &node(nc + 1, nr + 1)};
    Vertical out;
    for (std::size_t k = 0; k < 3; ++k) {
      out.base_m[k] = w[0] * n[0]->base_m[k] + w[1] * n[1]->base_m[k] + w[2] * n[2]->base_m[k] + w[3] * n[3]->base_m[k];
      out.up[k] = w[0] * n[0]->up[k] + w[1] * n[1]->up[k] + w[2] * n[2]->up[k] + w[3] * n[3]->up[k];
    }
    return out;
  }

 private:
  const Vertical& node(int c, int r) const { return nodes_[static_cast<std::size_t>(r * nodes_per_side_ + c)]; }

  int step_px_, nodes_per_side_;
  double inv_step_;
  std::vector<Vertical> nodes_;  // row-major, (span / step + 1)^2
};

}  // namespace strata::mapper::exporting

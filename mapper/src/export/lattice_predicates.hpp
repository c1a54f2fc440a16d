#pragma once
// Exact orientation and in-circle tests for points on the map's cell lattice. Coordinates are cell
// indices below 2^24, so the orientation fits int64 and the in-circle determinant (degree 4) fits
// int128: no rounding, so the co-circular points of a regular grid get an exact 0 and never a
// spurious flip (the failure the mapping notes measured in delaunator-cpp).
#include <cstdint>

namespace strata::mapper::exporting {

__extension__ using Int128 = __int128;  // GCC and Clang; __extension__ keeps -Wpedantic quiet

inline constexpr std::int32_t kLatticeLimit = 1 << 24;

struct LatticePoint {
  std::int32_t i = 0;  // cell column (east)
  std::int32_t j = 0;  // cell row (north)
  friend bool operator==(const LatticePoint&, const LatticePoint&) = default;
};

// > 0 when a, b, c turn counter-clockwise (x east, y north), 0 when collinear.
inline std::int64_t orient(LatticePoint a, LatticePoint b, LatticePoint c) {
  return std::int64_t{b.i - a.i} * (c.j - a.j) - std::int64_t{b.j - a.j} * (c.i - a.i);
}

// For counter-clockwise a, b, c: > 0 when d is strictly inside their circumcircle, 0 on it.
inline int incircle_sign(LatticePoint a, LatticePoint b, LatticePoint c, LatticePoint d) {
  const std::int64_t adx = a.i - d.i, ady = a.j - d.j, bdx = b.i - d.i, bdy = b.j - d.j, cdx = c.i - d.i, cdy = c.j - d.j;
  const Int128 det = Int128{adx * adx + ady * ady} * (bdx * cdy - cdx * bdy) + Int128{bdx * bdx + bdy * bdy} * (cdx * ady - adx * cdy) +
                     Int128{cdx * cdx + cdy * cdy} * (adx * bdy - bdx * ady);
  return det > 0 ? 1 : (det < 0 ? -1 : 0);
}

}  // namespace strata::mapper::exporting

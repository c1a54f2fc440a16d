#pragma once
// Seeded periodic value noise: a 256 x 256 lattice of uniform values in [-1, 1] (float), bilinearly
// interpolated, period 256 lattice cells. A lookup is a few loads and multiplies, cheap enough to put
// relief and texture on every ray. Coordinates are in lattice cells and must lie in (-30000, 30000).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace strata::sim::world {

struct NoiseSample {
  double value = 0.0;  // in [-1, 1]
  double d_da = 0.0;   // derivatives per lattice cell
  double d_db = 0.0;
};

class ValueNoise2d {
 public:
  static constexpr int kSize = 256;
  explicit ValueNoise2d(std::uint64_t seed);

  double value(double a, double b) const { return sample(a, b).value; }
  NoiseSample sample(double a, double b) const {
    // The offset is a multiple of the period, so truncation floors every coordinate in range.
    const double pa = a + kOffset, pb = b + kOffset;
    const auto ia = static_cast<std::int64_t>(pa), ib = static_cast<std::int64_t>(pb);
    const double fa = pa - static_cast<double>(ia), fb = pb - static_cast<double>(ib);
    const auto x0 = static_cast<std::size_t>(ia & (kSize - 1)), y0 = static_cast<std::size_t>(ib & (kSize - 1));
    const std::size_t x1 = (x0 + 1) & (kSize - 1), y1 = (y0 + 1) & (kSize - 1);
    const auto v00 = static_cast<double>(lattice_[y0 * kSize + x0]), v10 = static_cast<double>(lattice_[y0 * kSize + x1]);
    const auto v01 = static_cast<double>(lattice_[y1 * kSize + x0]), v11 = static_cast<double>(lattice_[y1 * kSize + x1]);
    const double bottom = v00 + (v10 - v00) * fa, top = v01 + (v11 - v01) * fa;
    NoiseSample s;
    s.value = bottom + (top - bottom) * fb;
    s.d_da = (v10 - v00) + ((v11 - v01) - (v10 - v00)) * fb;
    s.d_db = top - bottom;
    return s;
  }

 private:
  friend class PaddedValueNoise2d;
  static constexpr double kOffset = 32768.0;
  std::vector<float> lattice_;  // float: the table (256 KB) stays in a core's L2 cache
};

// The same noise (value() gives the same bits) from a table of doubles with the first row and column
// repeated after the last: no wrap of the upper neighbours and no float conversions per lookup, for
// renderers that sample it on every pixel. 516 KB; and, for float vector lookups (one load per lane),
// each cell's four corners (v00, v10, v01, v11) as floats, 1 MB.
class PaddedValueNoise2d {
 public:
  static constexpr int kSize = ValueNoise2d::kSize;
  static constexpr std::size_t kStride = kSize + 1;  // the table's row length
  static constexpr double kOffset = ValueNoise2d::kOffset;
  explicit PaddedValueNoise2d(const ValueNoise2d& noise);

  // For vectorised lookups that repeat value()'s arithmetic lane by lane.
  const double* table() const { return table_.data(); }
  // Corners of cell (x, y) at corners() + 4 (y kSize + x).
  const float* corners() const { return corners_.data(); }

  double value(double a, double b) const {
    const double pa = a + kOffset, pb = b + kOffset;
    const auto ia = static_cast<std::int64_t>(pa), ib = static_cast<std::int64_t>(pb);
    const double fa = pa - static_cast<double>(ia), fb = pb - static_cast<double>(ib);
    const double* v = table_.data() + static_cast<std::size_t>(ib & (kSize - 1)) * kStride +
                      static_cast<std::size_t>(ia & (kSize - 1));
    const double v00 = v[0], v10 = v[1], v01 = v[kStride], v11 = v[kStride + 1];
    const double bottom = v00 + (v10 - v00) * fa, top = v01 + (v11 - v01) * fa;
    return bottom + (top - bottom) * fb;
  }

 private:
  std::vector<double> table_;
  std::vector<float> corners_;
};

}  // namespace strata::sim::world

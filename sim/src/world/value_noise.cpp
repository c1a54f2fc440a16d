#include "strata/sim/world/value_noise.hpp"

#include "strata/core/random.hpp"

namespace strata::sim::world {

ValueNoise2d::ValueNoise2d(std::uint64_t seed) : lattice_(static_cast<std::size_t>(kSize) * kSize) {
  core::Rng rng(seed);
  for (float& v : lattice_) v = static_cast<float>(rng.uniform(-1.0, 1.0));
}

PaddedValueNoise2d::PaddedValueNoise2d(const ValueNoise2d& noise)
    : table_(kStride * kStride), corners_(std::size_t{4} * kSize * kSize) {
  const auto at = [&](std::size_t x, std::size_t y) { return noise.lattice_[(y % kSize) * kSize + x % kSize]; };
  for (std::size_t y = 0; y < kStride; ++y) {
    for (std::size_t x = 0; x < kStride; ++x) table_[y * kStride + x] = static_cast<double>(at(x, y));
  }
  for (std::size_t y = 0; y < kSize; ++y) {
    for (std::size_t x = 0; x < kSize; ++x) {
      float* c = corners_.data() + 4 * (y * kSize + x);
      c[0] = at(x, y);
      c[1] = at(x + 1, y);
      c[2] = at(x, y + 1);
      c[3] = at(x + 1, y + 1);
    }
  }
}

}  // namespace strata::sim::world

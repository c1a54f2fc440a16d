#include "strata/sim/world/value_noise.hpp"

#include "strata/core/random.hpp"

namespace strata::sim::world {

ValueNoise2d::ValueNoise2d(std::uint64_t seed) : lattice_(static_cast<std::size_t>(kSize) * kSize) {
  core::Rng rng(seed);
  for (float& v : lattice_) v = static_cast<float>(rng.uniform(-1.0, 1.0));
}

PaddedValueNoise2d::PaddedValueNoise2d(const ValueNoise2d& noise) : table_(kStride * kStride) {
  for (std::size_t y = 0; y < kStride; ++y) {
    for (std::size_t x = 0; x < kStride; ++x) {
      table_[y * kStride + x] = static_cast<double>(noise.lattice_[(y % kSize) * kSize + x % kSize]);
    }
  }
}

}  // namespace strata::sim::world

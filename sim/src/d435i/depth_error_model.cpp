#include "depth_error_model.hpp"

#include <bit>
#include <cstring>

namespace strata::sim {
namespace {

using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));
using U4 = std::uint16_t __attribute__((vector_size(8)));

F4 load4(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
F4 splat(float x) { return F4{x, x, x, x}; }
F4 select(I4 mask, F4 a, F4 b) {
  return std::bit_cast<F4>((mask & std::bit_cast<I4>(a)) | (~mask & std::bit_cast<I4>(b)));
}

// The counts of one pixel; the vector path below is this, lane by lane. A neighbour outside the image
// is passed as the pixel itself, which is never nearer than itself by the jump.
std::uint16_t pixel_counts(const DepthErrorRules& r, float z, float left, float right, float up, float down,
                           float albedo, float u, float deviate) {
  const float near_limit = z * r.near_fraction;
  const auto nearer = [near_limit](float n) { return (n > 0.0f) & (n < near_limit); };
  const bool edge = nearer(left) | nearer(right) | nearer(up) | nearer(down);
  const bool valid = (z >= r.min_depth_m) & (z <= r.max_depth_m) & (albedo >= r.dark_albedo_per_m2 * z * z) &
                     (u * z >= r.band_f_b_px_m) & !edge;
  float c = (z + r.sigma_per_z2 * z * z * deviate) * r.counts_per_m + 0.5f;
  c = c > 0.0f ? c : 0.0f;
  c = c < 65535.0f ? c : 65535.0f;
  return valid ? static_cast<std::uint16_t>(static_cast<std::int32_t>(c)) : std::uint16_t{0};
}

void put_counts(std::uint8_t* p, std::uint16_t counts) {
  p[0] = static_cast<std::uint8_t>(counts);
  p[1] = static_cast<std::uint8_t>(counts >> 8);
}

}  // namespace

void apply_depth_errors(const DepthErrorRules& r, std::span<const float> depth_m, std::span<const float> albedo,
                        std::size_t width, std::size_t height, std::span<const float> normal_table, core::Rng& rng,
                        std::uint8_t* out) {
  const std::size_t mask = normal_table.size() - 1;
  const float* noise = normal_table.data();
  const F4 lane_u{0.0f, 1.0f, 2.0f, 3.0f};
  const F4 near_fraction = splat(r.near_fraction), zero = splat(0.0f), min_depth = splat(r.min_depth_m),
           max_depth = splat(r.max_depth_m), dark = splat(r.dark_albedo_per_m2), band = splat(r.band_f_b_px_m),
           sigma_per_z2 = splat(r.sigma_per_z2), counts_per_m = splat(r.counts_per_m), half = splat(0.5f),
           max_counts = splat(65535.0f);
  for (std::size_t v = 0; v < height; ++v) {
    const float* row = depth_m.data() + v * width;
    const float* above = v > 0 ? row - width : row;
    const float* below = v + 1 < height ? row + width : row;
    const float* albedo_row = albedo.data() + v * width;
    std::uint8_t* out_row = out + 2 * v * width;
    const auto one_pixel = [&](std::size_t u, std::uint64_t bits) {
      const float left = row[u > 0 ? u - 1 : u], right = row[u + 1 < width ? u + 1 : u];
      put_counts(out_row + 2 * u, pixel_counts(r, row[u], left, right, above[u], below[u], albedo_row[u],
                                               static_cast<float>(u), noise[bits & mask]));
    };
    for (std::size_t u0 = 0; u0 < width; u0 += 4) {
      const std::uint64_t bits = rng.next_u64();
      if (u0 == 0 || u0 + 5 > width) {  // the row's ends: a neighbour may be missing
        for (std::size_t k = 0; k < 4 && u0 + k < width; ++k) one_pixel(u0 + k, bits >> (16 * k));
        continue;
      }
      const F4 z = load4(row + u0);
      const F4 near_limit = z * near_fraction;
      const auto nearer = [&](F4 n) { return (n > zero) & (n < near_limit); };
      const I4 edge = nearer(load4(row + u0 - 1)) | nearer(load4(row + u0 + 1)) | nearer(load4(above + u0)) |
                      nearer(load4(below + u0));
      const F4 u = splat(static_cast<float>(u0)) + lane_u;
      const I4 valid = (z >= min_depth) & (z <= max_depth) & (load4(albedo_row + u0) >= dark * z * z) &
                       (u * z >= band) & ~edge;
      const F4 deviate{noise[bits & mask], noise[(bits >> 16) & mask], noise[(bits >> 32) & mask],
                       noise[(bits >> 48) & mask]};
      F4 c = (z + sigma_per_z2 * z * z * deviate) * counts_per_m + half;
      c = select(c > zero, c, zero);
      c = select(c < max_counts, c, max_counts);
      const U4 counts = __builtin_convertvector(__builtin_convertvector(c, I4) & valid, U4);
      if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(out_row + 2 * u0, &counts, sizeof counts);
      } else {
        for (std::size_t k = 0; k < 4; ++k) put_counts(out_row + 2 * (u0 + k), counts[k]);
      }
    }
  }
}

}  // namespace strata::sim

#pragma once
// apply_depth_errors' loop for blocks of four pixels (SSE2, NEON) or, where the translation unit is
// built for AVX2 (depth_error_model_avx2.cpp), of eight: the same arithmetic lane by lane and the same
// draws in the same order, so the counts are the same bits either way. Internal linkage: each of the
// two translation units keeps its own copy, compiled for its own instruction set.
#include <bit>
#include <cstring>
#include <utility>

#include "depth_error_model.hpp"

namespace strata::sim {
namespace {

template <int N>
struct ErrorLanes;
template <>
struct ErrorLanes<4> {
  using F = float __attribute__((vector_size(16)));
  using I = std::int32_t __attribute__((vector_size(16)));
  using U = std::uint16_t __attribute__((vector_size(8)));
};
template <>
struct ErrorLanes<8> {
  using F = float __attribute__((vector_size(32)));
  using I = std::int32_t __attribute__((vector_size(32)));
  using U = std::uint16_t __attribute__((vector_size(16)));
};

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

template <int N>
struct ErrorBlock {
  using F = typename ErrorLanes<N>::F;
  using I = typename ErrorLanes<N>::I;
  using U = typename ErrorLanes<N>::U;

  static F load(const float* p) {
    F v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  template <std::size_t... k>
  static F broadcast(float x, std::index_sequence<k...>) {
    return F{(static_cast<void>(k), x)...};
  }
  static F splat(float x) { return broadcast(x, std::make_index_sequence<N>{}); }
  template <std::size_t... k>
  static F iota(std::index_sequence<k...>) {
    return F{static_cast<float>(k)...};
  }
  template <std::size_t... k>
  static F deviates(const std::uint64_t* draws, const float* noise, std::size_t mask, std::index_sequence<k...>) {
    return F{noise[(draws[k / 4] >> (16 * (k % 4))) & mask]...};
  }
  static F select(I mask, F a, F b) {
    return std::bit_cast<F>((mask & std::bit_cast<I>(a)) | (~mask & std::bit_cast<I>(b)));
  }

  // Pixels u0 .. u0 + N - 1 of a row, all with both horizontal neighbours; deviates from the N / 4 draws.
  static void run(const DepthErrorRules& r, const float* row, const float* above, const float* below,
                  const float* albedo_row, std::size_t u0, const std::uint64_t* draws, const float* noise,
                  std::size_t mask, std::uint8_t* out_row) {
    const F zero = splat(0.0f);
    const F z = load(row + u0);
    const F near_limit = z * splat(r.near_fraction);
    const auto nearer = [&](F n) { return (n > zero) & (n < near_limit); };
    const I edge = nearer(load(row + u0 - 1)) | nearer(load(row + u0 + 1)) | nearer(load(above + u0)) |
                   nearer(load(below + u0));
    // Built whole (lane-by-lane stores would stall the vector's load).
    const auto lanes = std::make_index_sequence<N>{};
    const F u = splat(static_cast<float>(u0)) + iota(lanes);
    const F deviate = deviates(draws, noise, mask, lanes);
    const I valid = (z >= splat(r.min_depth_m)) & (z <= splat(r.max_depth_m)) &
                    (load(albedo_row + u0) >= splat(r.dark_albedo_per_m2) * z * z) &
                    (u * z >= splat(r.band_f_b_px_m)) & ~edge;
    F c = (z + splat(r.sigma_per_z2) * z * z * deviate) * splat(r.counts_per_m) + splat(0.5f);
    c = select(c > zero, c, zero);
    c = select(c < splat(65535.0f), c, splat(65535.0f));
    const U counts = __builtin_convertvector(__builtin_convertvector(c, I) & valid, U);
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(out_row + 2 * u0, &counts, sizeof counts);
    } else {
      for (int k = 0; k < N; ++k) put_counts(out_row + 2 * (u0 + static_cast<std::size_t>(k)), counts[k]);
    }
  }
};

// apply_depth_errors with blocks of N (4 or 8) pixels; one draw per four pixels whatever N.
template <int N>
void depth_error_rows(const DepthErrorRules& r, std::span<const float> depth_m, std::span<const float> albedo,
                      std::size_t width, std::size_t height, std::size_t row_begin, std::size_t row_end,
                      std::span<const float> normal_table, core::Rng& rng, std::uint8_t* out) {
  const std::size_t mask = normal_table.size() - 1;
  const float* noise = normal_table.data();
  for (std::size_t v = row_begin; v < row_end; ++v) {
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
    for (std::size_t u0 = 0; u0 < width;) {
      // The row's ends go pixel by pixel (a neighbour may be missing).
      if (u0 == 0 || u0 + 5 > width) {
        const std::uint64_t bits = rng.next_u64();
        for (std::size_t k = 0; k < 4 && u0 + k < width; ++k) one_pixel(u0 + k, bits >> (16 * k));
        u0 += 4;
        continue;
      }
      std::uint64_t draws[2];
      if (N == 8 && u0 + 9 <= width) {
        draws[0] = rng.next_u64();
        draws[1] = rng.next_u64();
        ErrorBlock<N>::run(r, row, above, below, albedo_row, u0, draws, noise, mask, out_row);
        u0 += 8;
      } else {
        draws[0] = rng.next_u64();
        ErrorBlock<4>::run(r, row, above, below, albedo_row, u0, draws, noise, mask, out_row);
        u0 += 4;
      }
    }
  }
}

}  // namespace
}  // namespace strata::sim

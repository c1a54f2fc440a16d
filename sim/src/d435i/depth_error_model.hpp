#pragma once
// The D435i error model over a rendered frame (D435iScene's rules), in blocks of four pixels of float
// vector arithmetic (GCC/Clang vector extensions: SSE2 on x86-64, NEON on aarch64); the pixels at a row's
// ends go through the same arithmetic one at a time, so every pixel's counts are the same bits either way.
#include <cstddef>
#include <cstdint>
#include <span>

#include "strata/core/random.hpp"

namespace strata::sim {

struct DepthErrorRules {
  float min_depth_m = 0.3f, max_depth_m = 10.0f;
  float dark_albedo_per_m2 = 0.0015f;
  float near_fraction = 0.95f;  // a neighbour nearer than this fraction of z makes the pixel an edge
  float band_f_b_px_m = 0.0f;   // invalid where u · z < this (0: no band)
  float sigma_per_z2 = 0.0f;    // RMS depth error over z² (1/m)
  float counts_per_m = 1000.0f;
};

// Writes the little-endian Z16 counts (0 = invalid) of rows [row_begin, row_end) of a width · height
// frame to out (the whole frame's buffer); the rows next to the range must be rendered already. Every
// pixel takes a deviate from normal_table (its size a power of two) by 16 bits of the generator's draws,
// one draw per four pixels of a row, valid or not, so the sequence depends on the image size alone, and
// consecutive ranges draw as the whole frame at once.
void apply_depth_errors(const DepthErrorRules& rules, std::span<const float> depth_m, std::span<const float> albedo,
                        std::size_t width, std::size_t height, std::size_t row_begin, std::size_t row_end,
                        std::span<const float> normal_table, core::Rng& rng, std::uint8_t* out);

}  // namespace strata::sim

// apply_depth_errors in blocks of eight pixels, compiled for AVX2 (without FMA); depth_error_model.cpp
// calls it only on a processor that has AVX2.
#include "depth_error_model.hpp"

#include "depth_error_rows.hpp"

namespace strata::sim {

void apply_depth_errors_avx2(const DepthErrorRules& rules, std::span<const float> depth_m,
                             std::span<const float> albedo, std::size_t width, std::size_t height,
                             std::size_t row_begin, std::size_t row_end, std::span<const float> normal_table,
                             core::Rng& rng, std::uint8_t* out);

void apply_depth_errors_avx2(const DepthErrorRules& rules, std::span<const float> depth_m,
                             std::span<const float> albedo, std::size_t width, std::size_t height,
                             std::size_t row_begin, std::size_t row_end, std::span<const float> normal_table,
                             core::Rng& rng, std::uint8_t* out) {
  depth_error_rows<8>(rules, depth_m, albedo, width, height, row_begin, row_end, normal_table, rng, out);
}

}  // namespace strata::sim

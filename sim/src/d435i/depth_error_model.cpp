#include "depth_error_model.hpp"

#include "depth_error_rows.hpp"

namespace strata::sim {

#if defined(STRATA_D435I_AVX2_ERRORS)
// depth_error_model_avx2.cpp: eight pixels a block, the same counts.
void apply_depth_errors_avx2(const DepthErrorRules& rules, std::span<const float> depth_m,
                             std::span<const float> albedo, std::size_t width, std::size_t height,
                             std::size_t row_begin, std::size_t row_end, std::span<const float> normal_table,
                             core::Rng& rng, std::uint8_t* out);
#endif

void apply_depth_errors(const DepthErrorRules& r, std::span<const float> depth_m, std::span<const float> albedo,
                        std::size_t width, std::size_t height, std::size_t row_begin, std::size_t row_end,
                        std::span<const float> normal_table, core::Rng& rng,
                        std::uint8_t* out) {
#if defined(STRATA_D435I_AVX2_ERRORS)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    apply_depth_errors_avx2(r, depth_m, albedo, width, height, row_begin, row_end, normal_table, rng, out);
    return;
  }
#endif
  depth_error_rows<4>(r, depth_m, albedo, width, height, row_begin, row_end, normal_table, rng, out);
}

}  // namespace strata::sim

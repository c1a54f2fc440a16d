// render_run with the eight-lane kernel, compiled for AVX2 (without FMA: the lanes' arithmetic is the
// four-lane kernel's); render_row calls it only on a processor that has AVX2.
#include "mine_render_run.hpp"

namespace strata::sim::world {

template int MineWorld::render_run<true, 8>(const RowSetup&, int, std::span<float>, std::span<float>) const;
template int MineWorld::render_run<false, 8>(const RowSetup&, int, std::span<float>, std::span<float>) const;

}  // namespace strata::sim::world

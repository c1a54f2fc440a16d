#include "strata/rtos_sim/priority_map.hpp"

#include <algorithm>
#include <iterator>

namespace strata::rtos_sim {

PriorityMap map_priorities(std::span<const int> priorities, int lo, int hi) {
  std::vector<int> distinct(priorities.begin(), priorities.end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());

  PriorityMap out;
  out.levels.reserve(priorities.size());
  for (const int p : priorities) {
    const auto rank = std::distance(distinct.begin(), std::lower_bound(distinct.begin(), distinct.end(), p));
    const long level = static_cast<long>(lo) + static_cast<long>(rank);
    if (level > hi) out.compressed = true;
    out.levels.push_back(level > hi ? hi : static_cast<int>(level));
  }
  return out;
}

}  // namespace strata::rtos_sim

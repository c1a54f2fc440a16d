#pragma once
// Maps TaskSpec priorities (any ints, larger = more urgent) onto an OS priority range such as
// SCHED_FIFO's sched_get_priority_min..max, keeping their order and their ties.
#include <span>
#include <vector>

namespace strata::rtos_sim {

struct PriorityMap {
  std::vector<int> levels;  // one per input priority, in input order
  bool compressed = false;  // more distinct priorities than the range holds: the most urgent share `hi`
};

// Distinct priorities get consecutive levels from `lo` upward (the least urgent gets lo), so a small
// task set sits at the bottom of the range, below interrupt threads that feed it data.
PriorityMap map_priorities(std::span<const int> priorities, int lo, int hi);

}  // namespace strata::rtos_sim

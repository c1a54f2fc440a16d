#pragma once
// Fault injection for SimExecutive: consulted once per job, just before the job first runs.
#include "strata/core/random.hpp"
#include "strata/core/task.hpp"
#include "strata/core/time.hpp"

namespace strata::rtos_sim {

class FaultHook {
 public:
  virtual ~FaultHook() = default;
  struct Decision {
    core::Duration extra_cost{};  // added to the job's modelled cost (an overrun)
    bool skip = false;            // drop the job without running it (a stalled task)
  };
  // rng is the executive's seeded generator, so injected faults repeat with the seed.
  virtual Decision before_job(core::TaskId task, core::Timestamp release, core::Rng& rng) = 0;
};

}  // namespace strata::rtos_sim

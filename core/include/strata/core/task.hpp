#pragma once
// The unit of scheduling. A Task's step() does one bounded piece of work and returns: it never blocks,
// allocates or throws. The same Task objects run under rtos_sim's deterministic executive and on the
// daemon's Linux threads.
#include <cstdint>
#include <string_view>

#include "strata/core/time.hpp"

namespace strata::core {

class Task {
 public:
  virtual ~Task() = default;
  virtual std::string_view name() const = 0;
  // now: the executive's clock at the start of this run.
  virtual void step(Timestamp now) = 0;
};

using TaskId = std::uint16_t;

// Lets a producer (a driver, an emulator, a queue) wake an event-driven task. Non-blocking.
class TaskWaker {
 public:
  virtual ~TaskWaker() = default;
  virtual void wake(TaskId task) = 0;
};

}  // namespace strata::core

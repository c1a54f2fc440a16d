#pragma once
// The interface applications program against; SimExecutive and ThreadExecutive run the same tasks.
#include <cstddef>
#include <string_view>

#include "strata/core/status.hpp"
#include "strata/core/task.hpp"
#include "strata/core/time.hpp"
#include "strata/rtos_sim/task_spec.hpp"

namespace strata::rtos_sim {

class Executive : public core::TaskWaker {
 public:
  // Start-up only: fails once the executive has started. TaskIds are 0, 1, 2... in call order.
  virtual core::InitResult<core::TaskId> add_task(const TaskSpec& spec) = 0;
  // Safe to call from any task or thread, also while running.
  virtual TaskStats stats(core::TaskId task) const = 0;
  virtual std::size_t task_count() const = 0;
  // Empty for an unknown id.
  virtual std::string_view task_name(core::TaskId task) const = 0;
  // Time since the executive started (zero before).
  virtual core::Duration elapsed() const = 0;
};

}  // namespace strata::rtos_sim

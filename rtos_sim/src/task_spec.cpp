#include "strata/rtos_sim/task_spec.hpp"

#include <string>

namespace strata::rtos_sim {

namespace {

core::InitStatus reject(const TaskSpec& spec, const char* why) {
  return core::InitError{core::ErrorCode::config_error,
                         "rtos_sim task '" + std::string(spec.task->name()) + "': " + why};
}

}  // namespace

core::InitStatus validate_spec(const TaskSpec& spec) {
  if (spec.task == nullptr) {
    return core::InitError{core::ErrorCode::invalid_argument, "rtos_sim: task spec without a task"};
  }
  if (spec.period.ns < 0 || spec.offset.ns < 0 || spec.deadline.ns < 0) {
    return reject(spec, "period, offset and deadline must not be negative");
  }
  if (spec.cost.ns < 0 || spec.cost_jitter.ns < 0) return reject(spec, "cost and cost_jitter must not be negative");
  if (spec.cpu < -1) return reject(spec, "cpu must be -1 (any) or a CPU number");
  if (spec.kind == TaskKind::periodic) {
    if (spec.period.ns == 0) return reject(spec, "a periodic task needs a period > 0");
    if (effective_deadline(spec) > spec.period) {
      return reject(spec, "deadline must not exceed the period (one job per task is outstanding at a time)");
    }
  } else if (spec.deadline.ns == 0) {
    return reject(spec, "an event task needs a deadline > 0");
  }
  return core::Ok{};
}

}  // namespace strata::rtos_sim

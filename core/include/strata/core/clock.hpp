#pragma once
// Clocks. Everything that needs "now" takes a Clock&, never a global, so that the same code runs on
// CLOCK_MONOTONIC in the daemon and on the virtual time of rtos_sim in tests and replay.
#include "strata/core/time.hpp"

namespace strata::core {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Timestamp now() const = 0;
};

// CLOCK_MONOTONIC: never jumps with wall-clock changes; the kernel's GPIO and CAN timestamps use it too.
class MonotonicClock final : public Clock {
 public:
  Timestamp now() const override;
};

// Virtual time owned by a deterministic executive (rtos_sim) or a replay. Only moves forward.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(Timestamp start = Timestamp{}) : now_(start) {}
  Timestamp now() const override { return now_; }
  // Moves time to t; a t in the past is ignored (time never goes backwards) and reported as false.
  bool advance_to(Timestamp t) {
    if (t < now_) return false;
    now_ = t;
    return true;
  }

 private:
  Timestamp now_;
};

}  // namespace strata::core

#pragma once
// Small Task implementations shared by the rtos_sim tests.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "strata/core/task.hpp"

namespace strata::rtos_sim::testing {

// Counts its runs and remembers the time of the last one; optionally calls a hook from step().
class CountingTask final : public core::Task {
 public:
  explicit CountingTask(std::string name, std::function<void(core::Timestamp)> on_step = {})
      : name_(std::move(name)), on_step_(std::move(on_step)) {}
  std::string_view name() const override { return name_; }
  void step(core::Timestamp now) override {
    last_ns_.store(now.ns, std::memory_order_relaxed);
    runs_.fetch_add(1, std::memory_order_release);
    if (on_step_) on_step_(now);
  }
  std::uint64_t runs() const { return runs_.load(std::memory_order_acquire); }
  core::Timestamp last() const { return core::Timestamp{last_ns_.load(std::memory_order_relaxed)}; }

 private:
  std::string name_;
  std::function<void(core::Timestamp)> on_step_;
  std::atomic<std::uint64_t> runs_{0};
  std::atomic<std::int64_t> last_ns_{0};
};

// Records every step time (single-threaded use: SimExecutive). The vector is reserved up front so
// that recording does not allocate during a run.
class RecordingTask final : public core::Task {
 public:
  explicit RecordingTask(std::string name, std::size_t reserve = 1024) : name_(std::move(name)) {
    steps_.reserve(reserve);
  }
  std::string_view name() const override { return name_; }
  void step(core::Timestamp now) override {
    if (steps_.size() < steps_.capacity()) steps_.push_back(now);
  }
  const std::vector<core::Timestamp>& steps() const { return steps_; }

 private:
  std::string name_;
  std::vector<core::Timestamp> steps_;
};

}  // namespace strata::rtos_sim::testing

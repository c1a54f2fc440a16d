#pragma once
// SimExecutive's pending releases: a binary min-heap in fixed inline storage (never allocates),
// ordered by (time, priority with higher first, insertion sequence) so that equal keys pop in the
// order they were pushed and every run pops in the same order.
#include <cstddef>
#include <cstdint>
#include <utility>

#include "strata/core/static_vector.hpp"
#include "strata/core/task.hpp"
#include "strata/core/time.hpp"

namespace strata::rtos_sim {

struct SimEvent {
  core::Timestamp time{};
  int priority = 0;
  std::uint64_t seq = 0;  // set by EventQueue::push
  core::TaskId task = 0;
  std::uint64_t job = 0;  // periodic tasks: the release index k
};

template <std::size_t Capacity>
class EventQueue {
 public:
  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return heap_.size(); }
  bool empty() const { return heap_.empty(); }
  bool full() const { return heap_.full(); }

  // False (and nothing queued) when full.
  [[nodiscard]] bool push(SimEvent e) {
    e.seq = next_seq_++;
    if (!heap_.push_back(e)) return false;
    sift_up(heap_.size() - 1);
    return true;
  }
  // Precondition: !empty().
  const SimEvent& top() const { return heap_[0]; }
  SimEvent pop() {
    SimEvent out = heap_[0];
    heap_[0] = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) sift_down(0);
    return out;
  }

  static bool before(const SimEvent& a, const SimEvent& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.priority != b.priority) return a.priority > b.priority;
    return a.seq < b.seq;
  }

 private:
  void sift_up(std::size_t i) {
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!before(heap_[i], heap_[parent])) return;
      std::swap(heap_[i], heap_[parent]);
      i = parent;
    }
  }
  void sift_down(std::size_t i) {
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t best = i;
      const std::size_t left = 2 * i + 1;
      const std::size_t right = left + 1;
      if (left < n && before(heap_[left], heap_[best])) best = left;
      if (right < n && before(heap_[right], heap_[best])) best = right;
      if (best == i) return;
      std::swap(heap_[i], heap_[best]);
      i = best;
    }
  }

  core::StaticVector<SimEvent, Capacity> heap_;
  std::uint64_t next_seq_ = 0;
};

}  // namespace strata::rtos_sim

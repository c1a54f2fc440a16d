#pragma once
// A binary max-heap of ids 0..n-1 keyed by a double, whose keys can be changed or removed in place
// (the greedy triangulation re-scores every triangle an insertion touched). Equal keys order by the
// smaller id, so the result does not depend on the heap's history.
#include <cstdint>
#include <vector>

namespace strata::mapper::exporting {

class IndexedMaxHeap {
 public:
  bool empty() const { return heap_.empty(); }
  std::int32_t top() const { return heap_.front(); }
  double top_key() const { return key_[static_cast<std::size_t>(heap_.front())]; }

  // Inserts id, or moves it to its new key.
  void set(std::int32_t id, double key) {
    const auto u = static_cast<std::size_t>(id);
    if (u >= pos_.size()) {
      pos_.resize(u + 1, kAbsent);
      key_.resize(u + 1, 0.0);
    }
    key_[u] = key;
    if (pos_[u] == kAbsent) {
      pos_[u] = static_cast<std::int32_t>(heap_.size());
      heap_.push_back(id);
    }
    sift_down(sift_up(pos_[u]));
  }
  void remove(std::int32_t id) {
    const auto u = static_cast<std::size_t>(id);
    if (u >= pos_.size() || pos_[u] == kAbsent) return;
    const std::int32_t at = pos_[u];
    const std::int32_t last = heap_.back();
    heap_.pop_back();
    pos_[u] = kAbsent;
    if (last == id) return;
    heap_[static_cast<std::size_t>(at)] = last;
    pos_[static_cast<std::size_t>(last)] = at;
    sift_down(sift_up(at));
  }

 private:
  static constexpr std::int32_t kAbsent = -1;
  bool above(std::int32_t a, std::int32_t b) const {
    const double ka = key_[static_cast<std::size_t>(a)], kb = key_[static_cast<std::size_t>(b)];
    return ka > kb || (ka == kb && a < b);
  }
  void place(std::int32_t at, std::int32_t id) {
    heap_[static_cast<std::size_t>(at)] = id;
    pos_[static_cast<std::size_t>(id)] = at;
  }
  std::int32_t sift_up(std::int32_t at) {
    const std::int32_t id = heap_[static_cast<std::size_t>(at)];
    while (at > 0) {
      const std::int32_t parent = (at - 1) / 2;
      if (!above(id, heap_[static_cast<std::size_t>(parent)])) break;
      place(at, heap_[static_cast<std::size_t>(parent)]);
      at = parent;
    }
    place(at, id);
    return at;
  }
  void sift_down(std::int32_t at) {
    const std::int32_t id = heap_[static_cast<std::size_t>(at)];
    const auto n = static_cast<std::int32_t>(heap_.size());
    for (;;) {
      std::int32_t child = 2 * at + 1;
      if (child >= n) break;
      if (child + 1 < n && above(heap_[static_cast<std::size_t>(child + 1)], heap_[static_cast<std::size_t>(child)])) ++child;
      if (!above(heap_[static_cast<std::size_t>(child)], id)) break;
      place(at, heap_[static_cast<std::size_t>(child)]);
      at = child;
    }
    place(at, id);
  }

  std::vector<std::int32_t> heap_;
  std::vector<std::int32_t> pos_;
  std::vector<double> key_;
};

}  // namespace strata::mapper::exporting

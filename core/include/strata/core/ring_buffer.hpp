#pragma once
// A fixed-capacity ring that overwrites its oldest element when full (single thread; for history
// windows such as the estimator's delayed horizon). Counts what it overwrote so loss is never silent.
#include <array>
#include <cstddef>
#include <cstdint>

namespace strata::core {

template <typename T, std::size_t Capacity>
class RingBuffer {
  static_assert(Capacity > 0, "RingBuffer needs a capacity");

 public:
  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }
  std::uint64_t overwritten() const { return overwritten_; }

  // Appends v; when full, the oldest element is dropped and counted.
  void push(const T& v) {
    items_[(first_ + size_) % Capacity] = v;
    if (size_ == Capacity) {
      first_ = (first_ + 1) % Capacity;
      ++overwritten_;
    } else {
      ++size_;
    }
  }
  // Removes the oldest element; returns false when empty.
  bool pop_oldest(T& out) {
    if (size_ == 0) return false;
    out = items_[first_];
    first_ = (first_ + 1) % Capacity;
    --size_;
    return true;
  }
  void clear() { first_ = 0; size_ = 0; }

  // i = 0 is the oldest, size()-1 the newest.
  T& operator[](std::size_t i) { return items_[(first_ + i) % Capacity]; }
  const T& operator[](std::size_t i) const { return items_[(first_ + i) % Capacity]; }
  T& oldest() { return (*this)[0]; }
  const T& oldest() const { return (*this)[0]; }
  T& newest() { return (*this)[size_ - 1]; }
  const T& newest() const { return (*this)[size_ - 1]; }

 private:
  std::array<T, Capacity> items_{};
  std::size_t first_ = 0;
  std::size_t size_ = 0;
  std::uint64_t overwritten_ = 0;
};

}  // namespace strata::core

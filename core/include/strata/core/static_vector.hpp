#pragma once
// A vector with its capacity fixed at compile time and its storage inline: never allocates.
// push_back on a full vector returns false instead of growing.
#include <cstddef>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

namespace strata::core {

template <typename T, std::size_t Capacity>
class StaticVector {
  static_assert(Capacity > 0, "StaticVector needs a capacity");

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  StaticVector() = default;
  StaticVector(const StaticVector& o) { for (const T& v : o) emplace_back(v); }
  StaticVector& operator=(const StaticVector& o) {
    if (this != &o) { clear(); for (const T& v : o) emplace_back(v); }
    return *this;
  }
  ~StaticVector() { clear(); }

  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }

  [[nodiscard]] bool push_back(const T& v) { return emplace_back(v) != nullptr; }
  [[nodiscard]] bool push_back(T&& v) { return emplace_back(std::move(v)) != nullptr; }
  // Returns the new element, or nullptr when full.
  template <typename... Args>
  T* emplace_back(Args&&... args) {
    if (size_ == Capacity) return nullptr;
    T* slot = new (&storage_[size_ * sizeof(T)]) T(std::forward<Args>(args)...);
    ++size_;
    return slot;
  }
  void pop_back() { data()[--size_].~T(); }
  void clear() {
    while (size_ > 0) pop_back();
  }
  // Removes element i by moving the last one into its place (order not kept; O(1)).
  void erase_unordered(std::size_t i) {
    if (i + 1 != size_) data()[i] = std::move(data()[size_ - 1]);
    pop_back();
  }

  T* data() { return std::launder(reinterpret_cast<T*>(storage_)); }
  const T* data() const { return std::launder(reinterpret_cast<const T*>(storage_)); }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  T& back() { return data()[size_ - 1]; }
  const T& back() const { return data()[size_ - 1]; }
  iterator begin() { return data(); }
  iterator end() { return data() + size_; }
  const_iterator begin() const { return data(); }
  const_iterator end() const { return data() + size_; }
  std::span<T> span() { return {data(), size_}; }
  std::span<const T> span() const { return {data(), size_}; }

 private:
  alignas(T) unsigned char storage_[Capacity * sizeof(T)];
  std::size_t size_ = 0;
};

}  // namespace strata::core

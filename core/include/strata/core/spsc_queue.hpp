#pragma once
// Lock-free single-producer single-consumer queue with a power-of-two capacity fixed at compile time.
// Only acquire/release ordering; the head and tail live on separate cache lines, and each side keeps a
// cached copy of the other side's index so that it touches the shared line only when it must
// (the technique of Rigtorp's and Folly's SPSC queues).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

namespace strata::core {

inline constexpr std::size_t kCacheLineBytes = 64;

template <typename T, std::size_t Capacity>
class SpscQueue {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::is_nothrow_move_assignable_v<T>, "items move without throwing");

 public:
  static constexpr std::size_t capacity() { return Capacity; }

  // Producer side. Returns false (and counts a drop) when the queue is full.
  bool try_push(const T& v) { return emplace(v); }
  bool try_push(T&& v) { return emplace(std::move(v)); }

  // Consumer side. Returns false when empty.
  bool try_pop(T& out) {
    const std::size_t head = consumer_.head.load(std::memory_order_relaxed);
    if (head == consumer_.cached_tail) {
      consumer_.cached_tail = producer_.tail.load(std::memory_order_acquire);
      if (head == consumer_.cached_tail) return false;
    }
    out = std::move(slots_[head & kMask]);
    consumer_.head.store(head + 1, std::memory_order_release);
    return true;
  }

  // Approximate from either side; exact when the other side is idle.
  std::size_t size_approx() const {
    // head first: the tail read after it can only be larger, so the difference never underflows.
    const std::size_t head = consumer_.head.load(std::memory_order_acquire);
    return producer_.tail.load(std::memory_order_acquire) - head;
  }
  bool empty_approx() const { return size_approx() == 0; }
  // Pushes refused because the queue was full (written by the producer only).
  std::uint64_t dropped() const { return producer_.dropped.load(std::memory_order_relaxed); }

 private:
  static constexpr std::size_t kMask = Capacity - 1;

  template <typename U>
  bool emplace(U&& v) {
    const std::size_t tail = producer_.tail.load(std::memory_order_relaxed);
    if (tail - producer_.cached_head == Capacity) {
      producer_.cached_head = consumer_.head.load(std::memory_order_acquire);
      if (tail - producer_.cached_head == Capacity) {
        producer_.dropped.store(producer_.dropped.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[tail & kMask] = std::forward<U>(v);
    producer_.tail.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Each side's index shares a cache line with that side's cached copy of the other index, and the
  // two sides never share a line.
  struct alignas(kCacheLineBytes) ConsumerSide {
    std::atomic<std::size_t> head{0};  // next slot to read; counters never wrap in practice (2^64)
    std::size_t cached_tail = 0;
  };
  struct alignas(kCacheLineBytes) ProducerSide {
    std::atomic<std::size_t> tail{0};  // next slot to write
    std::size_t cached_head = 0;
    std::atomic<std::uint64_t> dropped{0};
  };
  ConsumerSide consumer_;
  ProducerSide producer_;
  alignas(kCacheLineBytes) T slots_[Capacity]{};
};

}  // namespace strata::core

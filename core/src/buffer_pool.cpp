#include "strata/core/buffer_pool.hpp"

#include <string>

namespace strata::core {

InitStatus BufferPool::init(std::size_t count, std::size_t bytes_each, const char* name) {
  if (storage_) return InitError{ErrorCode::invalid_argument, std::string("buffer pool ") + name + ": already initialised"};
  if (count == 0 || count >= kEnd || bytes_each == 0) {
    return InitError{ErrorCode::invalid_argument,
                     std::string("buffer pool ") + name + ": needs at least one buffer of at least one byte"};
  }
  stride_ = (bytes_each + kCacheAlign - 1) / kCacheAlign * kCacheAlign;
  storage_.reset(new (std::nothrow) std::byte[stride_ * count + kCacheAlign]);
  slots_.reset(new (std::nothrow) Slot[count]);
  if (!storage_ || !slots_) {
    storage_.reset();
    slots_.reset();
    return InitError{ErrorCode::capacity_exceeded, std::string("buffer pool ") + name + ": cannot allocate " +
                                                       std::to_string(count) + " x " + std::to_string(bytes_each) + " bytes"};
  }
  const auto raw = reinterpret_cast<std::uintptr_t>(storage_.get());
  base_ = storage_.get() + ((kCacheAlign - raw % kCacheAlign) % kCacheAlign);
  count_ = count;
  bytes_each_ = bytes_each;
  // Touch every page now so the first use on the real-time path does not page-fault.
  for (std::size_t i = 0; i < stride_ * count; i += 4096) base_[i] = std::byte{0};
  for (std::size_t i = 0; i < count; ++i) {
    slots_[i].next.store(i + 1 < count ? static_cast<std::uint32_t>(i + 1) : kEnd, std::memory_order_relaxed);
  }
  free_head_.store(pack(0, 0), std::memory_order_release);
  return Ok{};
}

BufferHandle BufferPool::acquire() {
  std::uint64_t head = free_head_.load(std::memory_order_acquire);
  for (;;) {
    const auto index = static_cast<std::uint32_t>(head);
    if (index == kEnd) {
      exhausted_.fetch_add(1, std::memory_order_relaxed);
      return BufferHandle{};
    }
    const std::uint32_t next = slots_[index].next.load(std::memory_order_relaxed);
    const std::uint64_t new_head = pack(static_cast<std::uint32_t>(head >> 32) + 1, next);
    if (free_head_.compare_exchange_weak(head, new_head, std::memory_order_acq_rel, std::memory_order_acquire)) {
      const std::uint32_t generation = slots_[index].generation.fetch_add(1, std::memory_order_acq_rel) + 1;
      in_use_.fetch_add(1, std::memory_order_relaxed);
      return BufferHandle{index, generation};
    }
  }
}

bool BufferPool::release(BufferHandle h) {
  if (!h.valid() || h.index >= count_ || (h.generation & 1u) == 0) {
    bad_releases_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  std::uint32_t expected = h.generation;
  if (!slots_[h.index].generation.compare_exchange_strong(expected, h.generation + 1, std::memory_order_acq_rel)) {
    bad_releases_.fetch_add(1, std::memory_order_relaxed);  // stale handle or double release
    return false;
  }
  in_use_.fetch_sub(1, std::memory_order_relaxed);
  std::uint64_t head = free_head_.load(std::memory_order_acquire);
  for (;;) {
    slots_[h.index].next.store(static_cast<std::uint32_t>(head), std::memory_order_relaxed);
    const std::uint64_t new_head = pack(static_cast<std::uint32_t>(head >> 32) + 1, h.index);
    if (free_head_.compare_exchange_weak(head, new_head, std::memory_order_acq_rel, std::memory_order_acquire)) {
      return true;
    }
  }
}

bool BufferPool::is_current(BufferHandle h) const {
  return h.valid() && h.index < count_ && (h.generation & 1u) == 1u &&
         slots_[h.index].generation.load(std::memory_order_acquire) == h.generation;
}

std::span<std::byte> BufferPool::data(BufferHandle h) {
  if (!is_current(h)) return {};
  return {base_ + stride_ * h.index, bytes_each_};
}

std::span<const std::byte> BufferPool::data(BufferHandle h) const {
  if (!is_current(h)) return {};
  return {base_ + stride_ * h.index, bytes_each_};
}

}  // namespace strata::core

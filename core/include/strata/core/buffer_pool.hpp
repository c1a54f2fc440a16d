#pragma once
// A pool of large buffers allocated once at init (e.g. 0.8 MB depth frames). Small, trivially copyable
// handles travel through the SPSC queues instead of the data; acquire/release are lock-free
// (a Treiber free-list whose head carries an ABA tag) so a driver thread can acquire and a consumer
// thread release. A stale or double release is refused and counted, never corrupts the free list.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "strata/core/status.hpp"

namespace strata::core {

struct BufferHandle {
  static constexpr std::uint32_t kInvalid = 0xFFFFFFFFu;
  std::uint32_t index = kInvalid;
  std::uint32_t generation = 0;  // which acquire this handle belongs to
  bool valid() const { return index != kInvalid; }
};

class BufferPool {
 public:
  BufferPool() = default;
  BufferPool(const BufferPool&) = delete;
  BufferPool& operator=(const BufferPool&) = delete;

  // Start-up only: allocates count buffers of bytes_each bytes (each 64-byte aligned).
  InitStatus init(std::size_t count, std::size_t bytes_each, const char* name);

  // Real-time path. Returns an invalid handle (and counts an exhaustion) when every buffer is in use.
  BufferHandle acquire();
  // Returns false, and counts it, for a handle that is not currently acquired.
  bool release(BufferHandle h);

  // The buffer's bytes; empty for a stale or invalid handle.
  std::span<std::byte> data(BufferHandle h);
  std::span<const std::byte> data(BufferHandle h) const;

  std::size_t count() const { return count_; }
  std::size_t bytes_each() const { return bytes_each_; }
  std::size_t in_use() const { return in_use_.load(std::memory_order_relaxed); }
  std::uint64_t exhausted_count() const { return exhausted_.load(std::memory_order_relaxed); }
  std::uint64_t bad_release_count() const { return bad_releases_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint32_t kEnd = 0xFFFFFFFFu;
  static constexpr std::size_t kCacheAlign = 64;
  static std::uint64_t pack(std::uint32_t tag, std::uint32_t index) {
    return (static_cast<std::uint64_t>(tag) << 32) | index;
  }
  bool is_current(BufferHandle h) const;

  struct Slot {
    std::atomic<std::uint32_t> next{kEnd};        // free-list link
    std::atomic<std::uint32_t> generation{0};     // odd while acquired
  };

  std::unique_ptr<std::byte[]> storage_;
  std::unique_ptr<Slot[]> slots_;
  std::size_t count_ = 0;
  std::size_t bytes_each_ = 0;
  std::size_t stride_ = 0;
  std::byte* base_ = nullptr;
  std::atomic<std::uint64_t> free_head_{pack(0, kEnd)};  // tag:32 | index:32
  std::atomic<std::size_t> in_use_{0};
  std::atomic<std::uint64_t> exhausted_{0};
  std::atomic<std::uint64_t> bad_releases_{0};
};

}  // namespace strata::core

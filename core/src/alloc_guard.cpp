// Counting replacements for the global allocation functions (see alloc_guard.hpp).
// They live in the same translation unit as AllocationGuard, so any program that calls the guard
// links them in.
#include "strata/core/alloc_guard.hpp"

#include <execinfo.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(STRATA_SANITIZED)
#define STRATA_COUNT_MALLOC 0
#else
#define STRATA_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}
#endif

namespace {

std::atomic<bool> g_frozen{false};
std::atomic<bool> g_abort{false};
std::atomic<std::uint64_t> g_count{0};
std::atomic<std::uint64_t> g_bytes{0};

void write_stderr(const char* text) {
  std::size_t n = 0;
  while (text[n] != '\0') ++n;
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, text, n);
}

void note_allocation(std::size_t bytes) {
  if (!g_frozen.load(std::memory_order_relaxed)) return;
  g_count.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(bytes, std::memory_order_relaxed);
  if (g_abort.load(std::memory_order_relaxed)) {
    g_frozen.store(false, std::memory_order_relaxed);  // the trace below must not recurse here
    write_stderr("strata: heap allocation after AllocationGuard::freeze(); stack:\n");
    void* frames[64];
    const int depth = backtrace(frames, 64);
    backtrace_symbols_fd(frames, depth, STDERR_FILENO);
    std::abort();
  }
}

void* raw_alloc(std::size_t bytes) {
#if STRATA_COUNT_MALLOC
  return __libc_malloc(bytes == 0 ? 1 : bytes);
#else
  return std::malloc(bytes == 0 ? 1 : bytes);
#endif
}

void* raw_aligned_alloc(std::size_t bytes, std::size_t alignment) {
#if STRATA_COUNT_MALLOC
  return __libc_memalign(alignment, bytes == 0 ? 1 : bytes);
#else
  void* p = nullptr;
  return posix_memalign(&p, alignment, bytes == 0 ? 1 : bytes) == 0 ? p : nullptr;
#endif
}

void* counted_new(std::size_t bytes) {
  note_allocation(bytes);
  void* p = raw_alloc(bytes);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void* counted_new_aligned(std::size_t bytes, std::align_val_t alignment) {
  note_allocation(bytes);
  void* p = raw_aligned_alloc(bytes, static_cast<std::size_t>(alignment));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

namespace strata::core {

void AllocationGuard::freeze() {
  // backtrace() loads libgcc_s on first use, which allocates: do it now, not in the abort path.
  void* warm[1];
  backtrace(warm, 1);
  g_count.store(0, std::memory_order_relaxed);
  g_bytes.store(0, std::memory_order_relaxed);
  g_frozen.store(true, std::memory_order_seq_cst);
}
void AllocationGuard::thaw() { g_frozen.store(false, std::memory_order_seq_cst); }
bool AllocationGuard::frozen() { return g_frozen.load(std::memory_order_relaxed); }
std::uint64_t AllocationGuard::allocations_since_freeze() { return g_count.load(std::memory_order_relaxed); }
std::uint64_t AllocationGuard::bytes_since_freeze() { return g_bytes.load(std::memory_order_relaxed); }
void AllocationGuard::abort_on_allocation(bool enabled) { g_abort.store(enabled, std::memory_order_relaxed); }
bool AllocationGuard::counts_malloc() {
  // Probed, not assumed: in a statically linked program libc's own malloc wins over the weak
  // replacements below.
  static const bool counted = [] {
    const bool was_frozen = g_frozen.exchange(true);
    const std::uint64_t before = g_count.load();
    void* (*volatile allocate)(std::size_t) = std::malloc;
    void* p = allocate(16);
    const bool seen = g_count.load() != before;
    g_count.store(before);
    g_frozen.store(was_frozen);
    std::free(p);
    return seen;
  }();
  return counted;
}

}  // namespace strata::core

// ---- global replacements -------------------------------------------------------------------------
void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_new_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new_aligned(n, a); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation(n);
  return raw_alloc(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation(n);
  return raw_alloc(n);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  note_allocation(n);
  return raw_aligned_alloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  note_allocation(n);
  return raw_aligned_alloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

#if STRATA_COUNT_MALLOC
// C allocations (from libraries too) are counted by interposing malloc/calloc/realloc; glibc's own
// implementation does the work, so free() needs no replacement. Weak, so that a statically linked
// program (the aarch64 tests under qemu) links: there libc's strong malloc wins and only operator new
// is counted, which counts_malloc() reports.
extern "C" {
__attribute__((weak)) void* malloc(std::size_t n) {
  note_allocation(n);
  return __libc_malloc(n);
}
__attribute__((weak)) void* calloc(std::size_t count, std::size_t n) {
  note_allocation(count * n);
  return __libc_calloc(count, n);
}
__attribute__((weak)) void* realloc(void* p, std::size_t n) {
  note_allocation(n);
  return __libc_realloc(p, n);
}
}
#endif

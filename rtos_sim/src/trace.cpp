#include "strata/rtos_sim/trace.hpp"

namespace strata::rtos_sim {

namespace {

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;
constexpr std::uint64_t kFnvPrime = 0x100000001b3ull;

// Little-endian byte by byte, so the hash does not depend on the host's layout or padding.
std::uint64_t mix(std::uint64_t hash, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) {
    hash ^= (value >> (8 * i)) & 0xffu;
    hash *= kFnvPrime;
  }
  return hash;
}

}  // namespace

const char* to_string(TraceKind kind) {
  switch (kind) {
    case TraceKind::release: return "release";
    case TraceKind::start: return "start";
    case TraceKind::preempt: return "preempt";
    case TraceKind::resume: return "resume";
    case TraceKind::complete: return "complete";
    case TraceKind::deadline_miss: return "deadline_miss";
    case TraceKind::skip: return "skip";
    case TraceKind::fault_skip: return "fault_skip";
  }
  return "unknown";
}

TraceLog::TraceLog(std::size_t capacity)
    : ring_(std::make_unique<TraceRecord[]>(capacity == 0 ? 1 : capacity)),
      capacity_(capacity == 0 ? 1 : capacity),
      hash_(kFnvOffset) {}

void TraceLog::record(const TraceRecord& r) {
  hash_ = mix(hash_, static_cast<std::uint64_t>(r.time.ns), 8);
  hash_ = mix(hash_, static_cast<std::uint64_t>(r.kind), 1);
  hash_ = mix(hash_, r.task, 2);
  hash_ = mix(hash_, r.job, 8);
  ring_[total_ % capacity_] = r;
  ++total_;
}

std::size_t TraceLog::size() const {
  return total_ < capacity_ ? static_cast<std::size_t>(total_) : capacity_;
}

const TraceRecord& TraceLog::operator[](std::size_t i) const {
  const std::uint64_t oldest = total_ - size();
  return ring_[(oldest + i) % capacity_];
}

}  // namespace strata::rtos_sim

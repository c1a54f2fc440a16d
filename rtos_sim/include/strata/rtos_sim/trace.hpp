#pragma once
// SimExecutive's schedule trace: a running FNV-1a hash over every record ever written (to compare whole
// runs cheaply) and the most recent records in a fixed ring (to inspect in tests).
#include <cstddef>
#include <cstdint>
#include <memory>

#include "strata/core/task.hpp"
#include "strata/core/time.hpp"

namespace strata::rtos_sim {

enum class TraceKind : std::uint8_t {
  release,        // a job was released (for event tasks possibly as a follow-up, see SimExecutive)
  start,          // a job ran for the first time; its step() was called at this time
  preempt,        // a higher-priority job took the CPU from it
  resume,         // a preempted job got the CPU back
  complete,       // its modelled cost was used up
  deadline_miss,  // it reached its absolute deadline without completing
  skip,           // a release instant got no job: the previous job was still outstanding
  fault_skip,     // a FaultHook dropped the job before it ran
};

const char* to_string(TraceKind kind);

struct TraceRecord {
  core::Timestamp time{};
  TraceKind kind = TraceKind::release;
  core::TaskId task = 0;
  std::uint64_t job = 0;  // index of the task's release instant: k-th period, or k-th wake

  bool operator==(const TraceRecord&) const = default;
};

class TraceLog {
 public:
  static constexpr std::size_t kDefaultCapacity = 4096;

  // Allocates the ring once, here.
  explicit TraceLog(std::size_t capacity = kDefaultCapacity);

  void record(const TraceRecord& r);

  // FNV-1a (64-bit) over each record's fields in a fixed byte order: the same on every platform.
  std::uint64_t hash() const { return hash_; }
  // Records ever written, including those the ring has dropped.
  std::uint64_t total() const { return total_; }
  std::size_t capacity() const { return capacity_; }
  // Records still held (the newest min(total, capacity)); index 0 is the oldest.
  std::size_t size() const;
  const TraceRecord& operator[](std::size_t i) const;

 private:
  std::unique_ptr<TraceRecord[]> ring_;
  std::size_t capacity_;
  std::uint64_t total_ = 0;
  std::uint64_t hash_;
};

}  // namespace strata::rtos_sim

#pragma once
// One replayed interface's logged events waiting for the driver, in log order: a ring of
// variable-size records in storage fixed at start-up. The log feed pushes, the replay device pops; both
// run on the replay's one thread (rtos_sim), so there is no synchronisation. A full queue refuses the
// event and counts it.
#include <cstdint>
#include <memory>
#include <string>

#include "strata/core/status.hpp"
#include "strata/hal/io_log/io_event.hpp"

namespace strata::hal::io_log {

class IoQueue {
 public:
  // Start-up: room for capacity_bytes of events (each costs its bytes plus a small header).
  core::InitStatus init(std::size_t capacity_bytes, std::string name);

  bool push(const IoEvent& event);
  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  // The oldest event; its spans stay valid until pop(). Only when !empty().
  const IoEvent& front() const { return front_; }
  void pop();
  std::uint64_t overflows() const { return overflows_; }
  const std::string& name() const { return name_; }

 private:
  struct Header;
  void load_front();

  std::string name_;
  std::unique_ptr<std::uint8_t[]> ring_;
  std::size_t capacity_ = 0;
  std::size_t head_ = 0;  // offset of the oldest record
  std::size_t tail_ = 0;  // offset where the next record goes
  std::size_t used_ = 0;  // bytes in use, wasted wrap space included
  std::size_t count_ = 0;
  IoEvent front_{};
  std::uint64_t overflows_ = 0;
};

}  // namespace strata::hal::io_log

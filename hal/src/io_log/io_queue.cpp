#include "strata/hal/io_log/io_queue.hpp"

#include <cstring>

namespace strata::hal::io_log {

// A record: this header, the request bytes, the response bytes, padded to 8. A header whose size is
// zero marks the rest of the ring as unused (the next record starts at offset 0).
struct IoQueue::Header {
  std::uint64_t record_bytes;
  std::int64_t time_ns;
  std::uint32_t tag;
  std::int32_t result;
  std::uint32_t request_bytes;
  std::uint32_t response_bytes;
  std::uint8_t call;
  std::uint8_t pad[7];
};

namespace {
constexpr std::size_t pad8(std::size_t n) { return (n + 7) / 8 * 8; }
}  // namespace

core::InitStatus IoQueue::init(std::size_t capacity_bytes, std::string name) {
  name_ = std::move(name);
  capacity_ = pad8(capacity_bytes + sizeof(Header));
  if (capacity_bytes == 0) {
    return core::InitError{core::ErrorCode::invalid_argument, "replay queue " + name_ + ": capacity must be positive"};
  }
  ring_ = std::make_unique_for_overwrite<std::uint8_t[]>(capacity_);  // no need to zero it
  return core::Ok{};
}

bool IoQueue::push(const IoEvent& e) {
  const std::size_t bytes = pad8(sizeof(Header) + e.request.size() + e.response.size());
  // Where the record goes: at tail_, or at 0 when it does not fit before the end (that space is lost
  // until the head passes it).
  std::size_t at = tail_;
  std::size_t waste = 0;
  if (capacity_ - tail_ < bytes) {
    at = 0;
    waste = capacity_ - tail_;
  }
  if (bytes > capacity_ || used_ + waste + bytes > capacity_ || (count_ > 0 && at == 0 && waste > 0 && bytes > head_)) {
    ++overflows_;
    return false;
  }
  if (waste > 0 && capacity_ - tail_ >= sizeof(Header)) {
    Header end{};
    std::memcpy(ring_.get() + tail_, &end, sizeof end);
  }
  Header h{};
  h.record_bytes = bytes;
  h.time_ns = e.time.ns;
  h.tag = e.tag;
  h.result = e.result;
  h.request_bytes = static_cast<std::uint32_t>(e.request.size());
  h.response_bytes = static_cast<std::uint32_t>(e.response.size());
  h.call = static_cast<std::uint8_t>(e.call);
  std::uint8_t* p = ring_.get() + at;
  std::memcpy(p, &h, sizeof h);
  if (!e.request.empty()) std::memcpy(p + sizeof h, e.request.data(), e.request.size());
  if (!e.response.empty()) std::memcpy(p + sizeof h + e.request.size(), e.response.data(), e.response.size());
  used_ += waste + bytes;
  tail_ = (at + bytes) % capacity_;
  if (count_++ == 0) {
    head_ = at;
    load_front();
  }
  return true;
}

void IoQueue::load_front() {
  Header h{};
  if (capacity_ - head_ < sizeof(Header)) {
    used_ -= capacity_ - head_;
    head_ = 0;
  }
  std::memcpy(&h, ring_.get() + head_, sizeof h);
  if (h.record_bytes == 0) {  // the wrap marker
    used_ -= capacity_ - head_;
    head_ = 0;
    std::memcpy(&h, ring_.get(), sizeof h);
  }
  const std::uint8_t* p = ring_.get() + head_ + sizeof h;
  front_ = IoEvent{core::Timestamp{h.time_ns}, static_cast<IoCall>(h.call), h.tag, h.result,
                   {p, h.request_bytes}, {p + h.request_bytes, h.response_bytes}};
}

void IoQueue::pop() {
  if (count_ == 0) return;
  Header h{};
  std::memcpy(&h, ring_.get() + head_, sizeof h);
  used_ -= h.record_bytes;
  head_ = (head_ + h.record_bytes) % capacity_;
  if (--count_ == 0) {
    head_ = tail_ = used_ = 0;
    return;
  }
  load_front();
}

}  // namespace strata::hal::io_log

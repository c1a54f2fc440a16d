#include <algorithm>
#include <cstring>

#include "strata/hal/io_log/replay_devices.hpp"

namespace strata::hal::io_log {

namespace {
// How far past now the log is read for a transaction's answer: the replay's schedule may run ahead
// of the recording's, but a call the log never answered must not drain the whole log into queues.
constexpr core::Duration kAnswerLookahead = core::Duration::seconds(1);

bool same_bytes(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size()) == 0);
}
}  // namespace

core::InitStatus ReplayChannel::init(std::size_t data_bytes, std::size_t transaction_bytes) {
  STRATA_CHECK(data_.init(data_bytes, name_ + " data"));
  return transactions_.init(transaction_bytes, name_ + " transactions");
}

const IoEvent* ReplayChannel::due_data() {
  const core::Timestamp now = clock_.now();
  feed_.fill_until(now);
  if (data_.empty() || data_.front().time > now) return nullptr;
  return &data_.front();
}

const IoEvent* ReplayChannel::answer(IoCall call, std::uint32_t tag, std::span<const std::uint8_t> request,
                                     std::span<const std::uint8_t> data_stage, core::Status* failure) {
  feed_.fill_until(clock_.now());
  // The answer may be logged a little later than the driver asks for it now (the replay's schedule
  // need not be the recording's): read ahead until this interface has one.
  const core::Timestamp limit = clock_.now() + kAnswerLookahead;
  while (transactions_.empty() && feed_.fill_next(limit)) {
  }
  if (transactions_.empty()) {
    ++counters_.log_exhausted;
    *failure = core::Status{core::ErrorCode::device_gone, "replay: the log has no answer for this call (ended, or diverged)"};
    return nullptr;
  }
  const IoEvent& logged = transactions_.front();
  // A control OUT transfer's data stage was logged as its response.
  const bool data_out = call == IoCall::usb_control && !data_stage.empty();
  if (logged.call != call || logged.tag != tag || !same_bytes(logged.request, request) ||
      (data_out && !same_bytes(logged.response, data_stage))) {
    ++counters_.divergences;
    transactions_.pop();
    *failure = core::Status{core::ErrorCode::io_error, "replay diverged: the driver's call differs from the log's"};
    return nullptr;
  }
  ++counters_.transactions;
  return &logged;
}

}  // namespace strata::hal::io_log

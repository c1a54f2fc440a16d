#include "strata/drivers/rplidar/driver.hpp"

#include <array>

namespace strata::drivers::rplidar {

namespace {
constexpr std::size_t kReadChunkBytes = 512;
constexpr int kMaxReadsPerStep = 16;
}  // namespace

const char* to_string(DriverState state) {
  switch (state) {
    case DriverState::stopping: return "stopping";
    case DriverState::await_info: return "await_info";
    case DriverState::await_health: return "await_health";
    case DriverState::resetting: return "resetting";
    case DriverState::await_samplerate: return "await_samplerate";
    case DriverState::await_stream: return "await_stream";
    case DriverState::scanning: return "scanning";
    case DriverState::backoff: return "backoff";
    case DriverState::stopped: return "stopped";
  }
  return "unknown";
}

RplidarDriver::RplidarDriver(hal::SerialPort& port, const core::Clock& clock, const DriverConfig& config)
    : port_(port), clock_(clock), config_(config), decoder_(*this) {}

void RplidarDriver::send(std::span<const std::uint8_t> bytes) {
  const auto r = port_.write(bytes);
  if (!r.ok() || r.value() != bytes.size()) ++io_errors_;
}

void RplidarDriver::request(Command cmd, DriverState next, core::Timestamp now) {
  std::array<std::uint8_t, 2> bytes{};
  send(std::span<const std::uint8_t>(bytes.data(), encode_request(cmd, bytes)));
  set_state(next);
  deadline_ = now + config_.answer_timeout;
}

void RplidarDriver::begin_startup(core::Timestamp now) {
  if (started_) ++restarts_;
  started_ = true;
  std::array<std::uint8_t, 2> bytes{};
  send(std::span<const std::uint8_t>(bytes.data(), encode_request(Command::stop, bytes)));
  builder_.reset();
  set_state(DriverState::stopping);
  deadline_ = now + config_.stop_settle;
}

void RplidarDriver::start_scan(core::Timestamp now) {
  if (!port_.set_dtr(false).ok()) ++io_errors_;  // DTR deasserted: the motor spins
  decoder_.reset();
  std::array<std::uint8_t, 16> bytes{};
  std::size_t n = 0;
  if (config_.mode == ScanMode::express) {
    n = encode_express_scan(0, bytes);  // working mode 0: legacy express capsules
    per_sample_ = core::Duration::microseconds(rate_.express_us);
  } else {
    n = encode_request(Command::scan, bytes);
    per_sample_ = core::Duration::microseconds(rate_.standard_us);
  }
  send(std::span<const std::uint8_t>(bytes.data(), n));
  set_state(DriverState::await_stream);
  deadline_ = now + config_.answer_timeout;
}

void RplidarDriver::step(core::Timestamp now) {
  if (state_ == DriverState::stopped) return;
  if (!started_) begin_startup(now);
  switch (state_) {
    case DriverState::stopping:
      if (now >= deadline_) {
        if (!port_.flush_input().ok()) ++io_errors_;
        decoder_.reset();
        request(Command::get_info, DriverState::await_info, now);
      }
      break;
    case DriverState::resetting:
      if (now >= deadline_) begin_startup(now);
      break;
    case DriverState::backoff:
      if (now >= deadline_) {
        resets_in_row_ = 0;
        begin_startup(now);
      }
      break;
    default:
      break;
  }
  read_and_decode(now);
  switch (state_) {
    case DriverState::await_info:
    case DriverState::await_health:
    case DriverState::await_samplerate:
    case DriverState::await_stream:
      if (now >= deadline_) {
        ++timeouts_;
        begin_startup(now);
      }
      break;
    case DriverState::scanning: {
      const core::Duration limit = got_data_ ? config_.data_timeout : config_.spin_up_timeout;
      if (now - last_data_ > limit) {
        ++timeouts_;
        begin_startup(now);
      }
      break;
    }
    default:
      break;
  }
  publish_counters();
}

void RplidarDriver::read_and_decode(core::Timestamp now) {
  std::array<std::uint8_t, kReadChunkBytes> buf{};
  for (int i = 0; i < kMaxReadsPerStep; ++i) {
    const auto r = port_.read(buf, core::Duration{});
    if (!r.ok()) {
      ++io_errors_;
      return;
    }
    const std::size_t n = r.value();
    if (n == 0) return;
    pending_.clear();
    decoder_.feed(std::span<const std::uint8_t>(buf.data(), n));
    if (!pending_.empty()) {
      got_data_ = true;
      last_data_ = now;
      timestamp_pending(now);
    }
    if (n < buf.size()) return;
  }
}

void RplidarDriver::timestamp_pending(core::Timestamp arrival) {
  const core::Duration latency = config_.transport_latency + decode_latency_;
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    const core::Timestamp t = sample_time(arrival, i, pending_.size(), per_sample_, latency);
    builder_.add(pending_[i], t, [this](const Revolution& rev) {
      if (queue_.try_push(rev)) ++revolutions_;
    });
  }
}

void RplidarDriver::on_sample(const Sample& sample) {
  if (state_ != DriverState::scanning) return;
  ++samples_;
  // Never full: a 512-byte chunk completes at most 7 capsules of 40 samples (or 103 nodes).
  (void)pending_.push_back(sample);
}

void RplidarDriver::on_stream(const Descriptor& descriptor) {
  const bool wanted = state_ == DriverState::await_stream &&
                      ((config_.mode == ScanMode::standard && descriptor.type == answer_type::measurement) ||
                       (config_.mode == ScanMode::express && (descriptor.type == answer_type::capsuled ||
                                                              descriptor.type == answer_type::dense_capsuled)));
  if (!wanted) {
    ++unexpected_answers_;
    return;
  }
  // The last sample of a record was measured before the record crossed the wire (10 bits a byte);
  // capsule formats also hand out a capsule's samples only when the next capsule has arrived.
  const std::int64_t baud = config_.baud > 0 ? config_.baud : 115200;
  decode_latency_ = core::Duration::nanoseconds(static_cast<std::int64_t>(descriptor.size) * 10 * 1'000'000'000 / baud);
  if (descriptor.type == answer_type::capsuled) decode_latency_ += per_sample_ * 32;
  if (descriptor.type == answer_type::dense_capsuled) decode_latency_ += per_sample_ * 40;
  set_state(DriverState::scanning);
  got_data_ = false;
  last_data_ = clock_.now();
}

void RplidarDriver::on_answer(const Descriptor& descriptor, std::span<const std::uint8_t> payload) {
  const core::Timestamp now = clock_.now();
  switch (state_) {
    case DriverState::await_info:
      if (descriptor.type == answer_type::device_info) {
        if (const auto info = parse_device_info(payload)) {
          info_ = *info;
          request(Command::get_health, DriverState::await_health, now);
          return;
        }
      }
      break;
    case DriverState::await_health:
      if (descriptor.type == answer_type::device_health) {
        if (const auto h = parse_health(payload)) {
          health_ = *h;
          if (h->status == HealthStatus::error) {
            if (resets_in_row_ >= config_.max_resets) {
              set_state(DriverState::backoff);
              deadline_ = now + config_.retry_backoff;
              return;
            }
            ++resets_in_row_;
            ++resets_;
            std::array<std::uint8_t, 2> bytes{};
            send(std::span<const std::uint8_t>(bytes.data(), encode_request(Command::reset, bytes)));
            set_state(DriverState::resetting);
            deadline_ = now + config_.reset_settle;
            return;
          }
          resets_in_row_ = 0;
          if (h->status == HealthStatus::warning) ++health_warnings_;
          request(Command::get_samplerate, DriverState::await_samplerate, now);
          return;
        }
      }
      break;
    case DriverState::await_samplerate:
      if (descriptor.type == answer_type::samplerate) {
        if (const auto rate = parse_samplerate(payload)) {
          rate_ = *rate;
          start_scan(now);
          return;
        }
      }
      break;
    default:
      break;
  }
  ++unexpected_answers_;
}

void RplidarDriver::publish_counters() {
  const DecoderCounters& d = decoder_.counters();
  shared_.samples.store(samples_, std::memory_order_relaxed);
  shared_.revolutions.store(revolutions_, std::memory_order_relaxed);
  shared_.protocol_errors.store(d.checksum_errors + d.check_bit_errors + d.bad_angles + unexpected_answers_,
                                std::memory_order_relaxed);
  shared_.checksum_errors.store(d.checksum_errors, std::memory_order_relaxed);
  shared_.check_bit_errors.store(d.check_bit_errors, std::memory_order_relaxed);
  shared_.resyncs.store(d.resyncs, std::memory_order_relaxed);
  shared_.discarded_bytes.store(d.discarded_bytes, std::memory_order_relaxed);
  shared_.restarts.store(restarts_, std::memory_order_relaxed);
  shared_.timeouts.store(timeouts_, std::memory_order_relaxed);
  shared_.health_warnings.store(health_warnings_, std::memory_order_relaxed);
  shared_.resets.store(resets_, std::memory_order_relaxed);
  shared_.io_errors.store(io_errors_, std::memory_order_relaxed);
  shared_.state.store(static_cast<std::uint8_t>(state_), std::memory_order_relaxed);
}

DriverCounters RplidarDriver::counters() const {
  DriverCounters c;
  c.samples = shared_.samples.load(std::memory_order_relaxed);
  c.revolutions = shared_.revolutions.load(std::memory_order_relaxed);
  c.revolution_drops = queue_.dropped();
  c.protocol_errors = shared_.protocol_errors.load(std::memory_order_relaxed);
  c.checksum_errors = shared_.checksum_errors.load(std::memory_order_relaxed);
  c.check_bit_errors = shared_.check_bit_errors.load(std::memory_order_relaxed);
  c.resyncs = shared_.resyncs.load(std::memory_order_relaxed);
  c.discarded_bytes = shared_.discarded_bytes.load(std::memory_order_relaxed);
  c.restarts = shared_.restarts.load(std::memory_order_relaxed);
  c.timeouts = shared_.timeouts.load(std::memory_order_relaxed);
  c.health_warnings = shared_.health_warnings.load(std::memory_order_relaxed);
  c.resets = shared_.resets.load(std::memory_order_relaxed);
  c.io_errors = shared_.io_errors.load(std::memory_order_relaxed);
  c.state = static_cast<DriverState>(shared_.state.load(std::memory_order_relaxed));
  return c;
}

void RplidarDriver::shutdown() {
  std::array<std::uint8_t, 2> bytes{};
  send(std::span<const std::uint8_t>(bytes.data(), encode_request(Command::stop, bytes)));
  if (!port_.set_dtr(true).ok()) ++io_errors_;  // DTR asserted: the motor stops
  set_state(DriverState::stopped);
  publish_counters();
}

}  // namespace strata::drivers::rplidar

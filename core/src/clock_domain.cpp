#include "strata/core/clock_domain.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace strata::core {

namespace {
// Once the drift is fitted, the offset estimate may still rise this fast to follow what the fit missed.
constexpr double kResidualDriftPpm = 20.0;
constexpr int kMinBucketsForFit = 3;
}  // namespace

ClockDomainTranslator::ClockDomainTranslator(const ClockDomainConfig& config)
    : config_(config),
      counter_mask_(config.counter_bits >= 64 ? ~std::uint64_t{0}
                                              : (std::uint64_t{1} << std::clamp(config.counter_bits, 1, 63)) - 1),
      bucket_span_ns_(std::max<std::int64_t>(1, config.drift_window.ns / kBuckets)) {}

void ClockDomainTranslator::reset() {
  *this = ClockDomainTranslator(config_);
}

void ClockDomainTranslator::anchor(std::int64_t device_ns, Timestamp host) {
  offset_ns_ = static_cast<double>(host.ns - device_ns);
  drift_ = 0.0;
  for (Bucket& b : buckets_) b = Bucket{};
  current_bucket_ = -1;
  add_envelope_point(device_ns, offset_ns_);
}

void ClockDomainTranslator::add_envelope_point(std::int64_t device_ns, double offset_ns) {
  const std::int64_t bucket = device_ns >= 0 ? device_ns / bucket_span_ns_ : -((-device_ns) / bucket_span_ns_) - 1;
  Bucket& slot = buckets_[((bucket % kBuckets) + kBuckets) % kBuckets];
  if (bucket != current_bucket_) {
    current_bucket_ = bucket;
    slot = Bucket{device_ns, offset_ns, true};
  } else if (offset_ns < slot.min_offset_ns) {
    slot.device_ns = device_ns;
    slot.min_offset_ns = offset_ns;
  } else {
    return;  // the envelope did not change
  }
  // Least-squares line through the bucket minima: offset = a + drift * device time.
  int n = 0;
  double mean_t = 0.0, mean_o = 0.0;
  for (const Bucket& b : buckets_) {
    if (!b.used) continue;
    ++n;
    mean_t += static_cast<double>(b.device_ns - device_ns);  // relative times keep doubles exact
    mean_o += b.min_offset_ns - offset_ns;
  }
  if (n < kMinBucketsForFit) return;
  mean_t /= n;
  mean_o /= n;
  double stt = 0.0, sto = 0.0;
  for (const Bucket& b : buckets_) {
    if (!b.used) continue;
    const double t = static_cast<double>(b.device_ns - device_ns) - mean_t;
    stt += t * t;
    sto += t * (b.min_offset_ns - offset_ns - mean_o);
  }
  if (stt <= 0.0) return;
  const double bound = config_.max_drift_ppm * 1e-6;
  drift_ = std::clamp(sto / stt, -bound, bound);
}

TranslatedTime ClockDomainTranslator::translate(std::uint64_t raw_counter, Timestamp host_arrival) {
  ++samples_;
  const std::uint64_t raw = raw_counter & counter_mask_;
  TranslatedTime out;
  if (!started_) {
    started_ = true;
    last_raw_ = raw;
    device_ticks_ = static_cast<std::int64_t>(raw);
    last_device_ns_ = device_ticks_ * config_.tick.ns;
    last_arrival_ = host_arrival;
    anchor(last_device_ns_, host_arrival);
    last_output_ = host_arrival;
    out.host = host_arrival;
    return out;
  }

  // Unwrap: the forward distance modulo the counter width; more than half the range means backwards.
  const std::uint64_t forward = (raw - last_raw_) & counter_mask_;
  const std::uint64_t half = (counter_mask_ >> 1) + 1;
  const bool backwards = forward >= half;
  const std::int64_t delta_ticks =
      backwards ? -static_cast<std::int64_t>((counter_mask_ - forward) + 1) : static_cast<std::int64_t>(forward);
  out.wrapped = !backwards && raw < last_raw_;
  if (out.wrapped) ++wraps_;
  last_raw_ = raw;
  device_ticks_ += delta_ticks;
  const std::int64_t device_ns = device_ticks_ * config_.tick.ns;
  const Duration device_elapsed{device_ns - last_device_ns_};
  const Duration host_elapsed = host_arrival - last_arrival_;
  last_arrival_ = host_arrival;

  if (delta_ticks == 0) {
    ++repeats_;
    out.repeated = true;
    out.host = last_output_;
    return out;
  }

  const Duration disagreement = device_elapsed - host_elapsed;
  if (backwards || disagreement > config_.jump_threshold || disagreement < -config_.jump_threshold) {
    ++jumps_;
    out.jumped = true;
    anchor(device_ns, host_arrival);
  } else {
    const double dt = static_cast<double>(device_elapsed.ns);
    const bool fitted = std::count_if(std::begin(buckets_), std::end(buckets_),
                                      [](const Bucket& b) { return b.used; }) >= kMinBucketsForFit;
    const double slack_ppm = fitted ? kResidualDriftPpm : config_.max_drift_ppm;
    const double predicted = offset_ns_ + drift_ * dt + slack_ppm * 1e-6 * std::fabs(dt);
    const double observed = static_cast<double>(host_arrival.ns - device_ns);
    offset_ns_ = std::min(predicted, observed);
    add_envelope_point(device_ns, observed);
  }
  last_device_ns_ = device_ns;

  Timestamp host{device_ns + static_cast<std::int64_t>(std::llround(offset_ns_))};
  host = std::min(host, host_arrival);  // a sample cannot be stamped after it arrived
  host = std::max(host, last_output_);  // nor before the previous one
  last_output_ = host;
  out.host = host;
  return out;
}

}  // namespace strata::core

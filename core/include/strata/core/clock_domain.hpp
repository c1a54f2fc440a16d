#pragma once
// Maps a device's own timestamps onto host time. Device clocks are counters that wrap (a 32-bit µs
// counter wraps every 71.6 min), drift (tens of ppm) and jump or repeat (the D435i IMU on Jetsons does
// all three). The translator
//   1. unwraps the counter into a 64-bit device time,
//   2. estimates offset and drift from the lower envelope of (host arrival − device time): arrival is
//      always late by a non-negative transport delay, so the smallest differences carry the offset
//      (Olson, "A passive solution to the sensor synchronization problem", IROS 2010),
//   3. detects jumps (device and host elapsed times disagree by more than a bound) and re-anchors,
//   4. never returns a host time earlier than the previous one or later than the arrival time.
#include <cstdint>

#include "strata/core/time.hpp"

namespace strata::core {

struct ClockDomainConfig {
  int counter_bits = 32;                           // width of the device counter (1..64)
  Duration tick = Duration::microseconds(1);       // one device count
  Duration jump_threshold = Duration::milliseconds(50);  // |Δdevice − Δhost| beyond this is a jump
  double max_drift_ppm = 200.0;                    // bound used to let the offset estimate rise
  Duration drift_window = Duration::seconds(10);   // span of envelope points used for the drift fit
};

struct TranslatedTime {
  Timestamp host;        // the sample's time on the host clock
  bool wrapped = false;  // the device counter wrapped at this sample
  bool jumped = false;   // a jump was detected and the translator re-anchored
  bool repeated = false; // the device time equals the previous one
};

class ClockDomainTranslator {
 public:
  explicit ClockDomainTranslator(const ClockDomainConfig& config = {});

  // raw_counter: the device's timestamp as sent; host_arrival: when the host received it.
  TranslatedTime translate(std::uint64_t raw_counter, Timestamp host_arrival);
  void reset();

  // Drift of the device clock against the host, in parts per million (positive: device runs slow).
  double drift_ppm() const { return drift_ * 1e6; }
  // Current offset estimate: host ≈ device + offset at the last sample.
  Duration offset() const { return Duration{static_cast<std::int64_t>(offset_ns_)}; }
  std::uint64_t samples() const { return samples_; }
  std::uint64_t wraps() const { return wraps_; }
  std::uint64_t jumps() const { return jumps_; }
  std::uint64_t repeats() const { return repeats_; }

 private:
  void anchor(std::int64_t device_ns, Timestamp host);
  void add_envelope_point(std::int64_t device_ns, double offset_ns);

  ClockDomainConfig config_;
  std::uint64_t counter_mask_;
  bool started_ = false;
  std::uint64_t last_raw_ = 0;
  std::int64_t device_ticks_ = 0;   // unwrapped device counter
  std::int64_t last_device_ns_ = 0;
  Timestamp last_arrival_{};
  Timestamp last_output_{};
  double offset_ns_ = 0.0;          // host − device at last_device_ns_
  double drift_ = 0.0;              // d(offset)/d(device time)

  // Lower-envelope points for the drift fit: one per bucket (the minimum offset in the bucket).
  static constexpr int kBuckets = 16;
  struct Bucket {
    std::int64_t device_ns = 0;
    double min_offset_ns = 0.0;
    bool used = false;
  };
  Bucket buckets_[kBuckets]{};
  std::int64_t bucket_span_ns_;
  std::int64_t current_bucket_ = -1;

  std::uint64_t samples_ = 0, wraps_ = 0, jumps_ = 0, repeats_ = 0;
};

}  // namespace strata::core

#pragma once
// Joins an IMU's two streams into the estimator's samples. The BMI055's accelerometer and gyroscope
// are separate dies on their own oscillators, so their samples neither share times nor rates: each
// accelerometer sample waits until the gyroscope has a sample at or after its time and takes the rate
// interpolated between the two gyroscope samples around it. Groups of `decimation` joined samples are
// then averaged into one: the estimator treats a sample as the mean over the interval since the
// previous one, which the average is (2 kHz in, 500 Hz out by default). Fixed rings, no allocation.
#include <cstddef>
#include <cstdint>

#include "strata/core/ring_buffer.hpp"
#include "strata/estimator/ins/imu_sample.hpp"

namespace strata::apps {

struct ImuCombinerCounters {
  std::uint64_t accel_dropped = 0;   // waited too long for the gyroscope (it stopped or lags > ring)
  std::uint64_t out_of_order = 0;    // a sample older than its stream's previous one
  std::uint64_t emitted = 0;
};

class ImuCombiner {
 public:
  explicit ImuCombiner(int decimation = 4) : decimation_(decimation < 1 ? 1 : decimation) {}

  void add_gyro(core::Timestamp t, const estimator::Vec3& rate_rad_s);
  void add_accel(core::Timestamp t, const estimator::Vec3& specific_force_m_s2);
  // The next estimator sample, when one is complete.
  bool pop(estimator::ImuSample& out);
  const ImuCombinerCounters& counters() const { return counters_; }

 private:
  struct Timed {
    core::Timestamp t;
    estimator::Vec3 v;
  };
  bool gyro_at(core::Timestamp t, estimator::Vec3& rate) const;

  int decimation_;
  core::RingBuffer<Timed, 64> accel_;  // waiting for the gyroscope: 32 ms at 2 kHz
  core::RingBuffer<Timed, 16> gyro_;   // the latest gyroscope samples
  estimator::ImuSample sum_{};
  int summed_ = 0;
  ImuCombinerCounters counters_;
};

}  // namespace strata::apps

#include "strata/estimator/stereo/feature_set.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace strata::estimator::stereo {

void FeatureSet::reserve(std::size_t capacity, DescriptorMetric metric, std::size_t descriptor_size) {
  capacity_ = capacity;
  metric_ = metric;
  descriptor_size_ = descriptor_size;
  raw_px_.reserve(capacity);
  rect_px_.reserve(capacity);
  floats_.clear();
  bytes_.clear();
  if (metric == DescriptorMetric::euclidean_float) floats_.reserve(capacity * descriptor_size);
  else bytes_.reserve(capacity * descriptor_size);
  clear();
}

void FeatureSet::clear() {
  raw_px_.clear();
  rect_px_.clear();
  floats_.clear();
  bytes_.clear();
}

bool FeatureSet::add_float(const Eigen::Vector2d& raw_px, const float* descriptor, std::size_t size) {
  if (metric_ != DescriptorMetric::euclidean_float || size != descriptor_size_ || raw_px_.size() >= capacity_) return false;
  raw_px_.push_back(raw_px);
  rect_px_.push_back(raw_px);
  floats_.insert(floats_.end(), descriptor, descriptor + size);
  return true;
}

bool FeatureSet::add_binary(const Eigen::Vector2d& raw_px, const std::uint8_t* descriptor, std::size_t size) {
  if (metric_ != DescriptorMetric::hamming_binary || size != descriptor_size_ || raw_px_.size() >= capacity_) return false;
  raw_px_.push_back(raw_px);
  rect_px_.push_back(raw_px);
  bytes_.insert(bytes_.end(), descriptor, descriptor + size);
  return true;
}

double FeatureSet::distance(std::size_t i, const FeatureSet& other, std::size_t j) const {
  const std::size_t n = descriptor_size_;
  if (metric_ == DescriptorMetric::euclidean_float) {
    const float* a = floats_.data() + i * n;
    const float* b = other.floats_.data() + j * n;
    float sum = 0.0f;
    for (std::size_t k = 0; k < n; ++k) {
      const float d = a[k] - b[k];
      sum += d * d;
    }
    return std::sqrt(static_cast<double>(sum));
  }
  const std::uint8_t* a = bytes_.data() + i * n;
  const std::uint8_t* b = other.bytes_.data() + j * n;
  int bits = 0;
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    std::uint64_t wa = 0, wb = 0;
    std::memcpy(&wa, a + k, 8);
    std::memcpy(&wb, b + k, 8);
    bits += std::popcount(wa ^ wb);
  }
  for (; k < n; ++k) bits += std::popcount(static_cast<unsigned>(a[k] ^ b[k]));
  return static_cast<double>(bits);
}

}  // namespace strata::estimator::stereo

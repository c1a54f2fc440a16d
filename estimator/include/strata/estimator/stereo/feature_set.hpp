#pragma once
// The features of one image: raw and rectified pixel positions and descriptors, in storage reserved
// once for a maximum count (no allocation per frame while a frame stays within it). Float
// descriptors (SIFT) are compared by Euclidean distance, binary ones (ORB, AKAZE's MLDB) by Hamming.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace strata::estimator::stereo {

enum class DescriptorMetric : std::uint8_t { euclidean_float, hamming_binary };

class FeatureSet {
 public:
  // `descriptor_size`: floats for euclidean_float, bytes for hamming_binary.
  void reserve(std::size_t capacity, DescriptorMetric metric, std::size_t descriptor_size);
  void clear();
  // False (nothing added) when the set is full or `descriptor` has the wrong size.
  bool add_float(const Eigen::Vector2d& raw_px, const float* descriptor, std::size_t size);
  bool add_binary(const Eigen::Vector2d& raw_px, const std::uint8_t* descriptor, std::size_t size);

  std::size_t size() const { return raw_px_.size(); }
  std::size_t capacity() const { return capacity_; }
  DescriptorMetric metric() const { return metric_; }
  std::size_t descriptor_size() const { return descriptor_size_; }
  const Eigen::Vector2d& raw_px(std::size_t i) const { return raw_px_[i]; }
  const Eigen::Vector2d& rect_px(std::size_t i) const { return rect_px_[i]; }
  void set_rect_px(std::size_t i, const Eigen::Vector2d& p) { rect_px_[i] = p; }
  // Euclidean or Hamming distance between feature i here and feature j of `other` (same metric).
  double distance(std::size_t i, const FeatureSet& other, std::size_t j) const;

 private:
  std::size_t capacity_ = 0, descriptor_size_ = 0;
  DescriptorMetric metric_ = DescriptorMetric::euclidean_float;
  std::vector<Eigen::Vector2d> raw_px_, rect_px_;
  std::vector<float> floats_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace strata::estimator::stereo

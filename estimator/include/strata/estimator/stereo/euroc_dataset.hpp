#pragma once
// A EuRoC MAV dataset folder (ASL format): mav0/imu0/data.csv, mav0/cam{0,1}/data.csv with data/*.png,
// and each sensor's sensor.yaml (intrinsics, distortion, T_BS, rate). Offline tooling: allocates freely.
//
// The yaml is read by a small strict reader of just the keys used (the estimator does not link
// yaml-cpp): a missing or malformed key is an error naming the file and the key. A broken csv line
// (wrong column count, a non-number, a time not after the previous one) is skipped, counted and
// reported with its file and line. A stereo pair is kept when both PNGs exist; rows without one are
// counted (the micro subset's cam1 lists 4 rows without a PNG).
#include <cstdint>
#include <string>
#include <vector>

#include "strata/core/status.hpp"
#include "strata/estimator/ins/imu_noise.hpp"
#include "strata/estimator/ins/imu_sample.hpp"
#include "strata/estimator/stereo/camera_model.hpp"

namespace strata::estimator::stereo {

struct EurocStereoFrame {
  core::Timestamp t;  // shared by both cameras (synchronised stereo)
  std::string left_png, right_png;
};

struct EurocImu {
  std::vector<ImuSample> samples;  // strictly increasing in time
  ImuNoise noise;                  // from imu0/sensor.yaml (densities; saturation left at the defaults)
  double rate_hz = 0.0;
};

struct EurocDataset {
  StereoRig rig;
  double camera_rate_hz = 0.0;
  EurocImu imu;
  std::vector<EurocStereoFrame> frames;  // increasing in time
  // What was skipped, each also described in `warnings`.
  std::uint64_t bad_csv_lines = 0;
  std::uint64_t rows_without_png = 0;     // a listed image whose file is missing
  std::uint64_t rows_without_partner = 0; // a stamp listed by one camera only
  std::vector<std::string> warnings;
};

// `root` is the folder holding mav0/ (or mav0 itself).
core::InitResult<EurocDataset> read_euroc(const std::string& root);

// The strict sensor.yaml key reader, exposed for its tests and fuzz target: the numbers of the
// `key:` line (a scalar or a flow list) or, for a matrix key (T_BS), of its `data:` list.
core::InitResult<std::vector<double>> euroc_yaml_numbers(const std::string& text, const std::string& key,
                                                         const std::string& source);

}  // namespace strata::estimator::stereo

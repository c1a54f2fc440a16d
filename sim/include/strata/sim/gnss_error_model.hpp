#pragma once
// The position error of a simulated GNSS receiver (docs/simulation.md, GNSS): per ENU axis a
// first-order Gauss–Markov process, stationary at the model's sigma. The UBX emulator adds it to each
// epoch; the survey image writer (apps/sim_survey_images.hpp) tags photos with it.
#include <cstdint>

#include <Eigen/Core>

#include "strata/core/random.hpp"

namespace strata::sim {

enum class GnssQuality : std::uint8_t { standard, rtk_fixed };

struct GnssErrorModel {
  double sigma_h_m;         // 1-sigma per horizontal axis
  double sigma_v_m;
  double correlation_s;     // the Gauss–Markov time constant
  double reported_h_acc_m;  // what the receiver reports as its accuracy (NAV-PVT hAcc, vAcc)
  double reported_v_acc_m;
};

// Standard: 1.0 m per horizontal axis, 2.0 m vertical, correlated over 60 s, as an L1 receiver
// without corrections shows; RTK fixed: 1 cm / 2 cm, nearly white (1 s).
const GnssErrorModel& gnss_error_model(GnssQuality quality);

class GnssPositionError {
 public:
  explicit GnssPositionError(const GnssErrorModel& model) : model_(model) {}
  // Advances the process by dt_s, drawing east, north, up from rng in that order; starts at zero.
  const Eigen::Vector3d& step(double dt_s, core::Rng& rng);
  const Eigen::Vector3d& enu_m() const { return error_enu_m_; }

 private:
  GnssErrorModel model_;
  Eigen::Vector3d error_enu_m_ = Eigen::Vector3d::Zero();
};

}  // namespace strata::sim

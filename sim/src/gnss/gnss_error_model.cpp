#include "strata/sim/gnss_error_model.hpp"

#include <cmath>

namespace strata::sim {

namespace {
constexpr GnssErrorModel kStandard{1.0, 2.0, 60.0, 2.5, 4.0};
constexpr GnssErrorModel kRtkFixed{0.01, 0.02, 1.0, 0.014, 0.02};
}  // namespace

const GnssErrorModel& gnss_error_model(GnssQuality quality) {
  return quality == GnssQuality::rtk_fixed ? kRtkFixed : kStandard;
}

const Eigen::Vector3d& GnssPositionError::step(double dt_s, core::Rng& rng) {
  const double a = std::exp(-dt_s / model_.correlation_s);
  const double b = std::sqrt(1.0 - a * a);
  error_enu_m_.x() = a * error_enu_m_.x() + b * rng.normal(0.0, model_.sigma_h_m);
  error_enu_m_.y() = a * error_enu_m_.y() + b * rng.normal(0.0, model_.sigma_h_m);
  error_enu_m_.z() = a * error_enu_m_.z() + b * rng.normal(0.0, model_.sigma_v_m);
  return error_enu_m_;
}

}  // namespace strata::sim

#include "strata/mapper/geodetic_anchor.hpp"

#include <cmath>
#include <string>

#include <GeographicLib/UTMUPS.hpp>

namespace strata::mapper {

core::InitResult<MapGeoreference> georeference_of(const GeodeticAnchor& a) {
  auto refuse = [&](const char* what) {
    return core::InitError{core::ErrorCode::invalid_argument,
                           std::string("geodetic anchor (") + std::to_string(a.latitude_deg) + ", " + std::to_string(a.longitude_deg) +
                               ", " + std::to_string(a.height_m) + "): " + what};
  };
  if (!std::isfinite(a.latitude_deg) || !std::isfinite(a.longitude_deg) || !std::isfinite(a.height_m)) {
    return refuse("every coordinate must be finite");
  }
  if (std::fabs(a.longitude_deg) > 180.0) return refuse("longitude must be within [-180, 180] deg");
  // UTM covers [-80, 84) deg; beyond lie the polar caps (UPS), which no export here writes.
  if (a.latitude_deg < -80.0 || a.latitude_deg >= 84.0) return refuse("latitude must be within UTM's [-80, 84) deg");
  MapGeoreference g;
  g.anchor = a;
  g.utm_zone = GeographicLib::UTMUPS::StandardZone(a.latitude_deg, a.longitude_deg);
  g.utm_north = a.latitude_deg >= 0.0;
  return g;
}

}  // namespace strata::mapper

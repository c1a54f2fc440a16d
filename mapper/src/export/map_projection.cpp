#include "map_projection.hpp"

#include <vector>

namespace strata::mapper::exporting {

namespace {
constexpr double kUtmFalseEasting_m = 500000.0;
constexpr double kUtmSouthFalseNorthing_m = 10000000.0;
}  // namespace

MapProjection::MapProjection(const MapGeoreference& georeference)
    : georeference_(georeference),
      local_(georeference.anchor.latitude_deg, georeference.anchor.longitude_deg, georeference.anchor.height_m),
      central_meridian_deg_(6.0 * georeference.utm_zone - 183.0),
      false_northing_m_(georeference.utm_north ? 0.0 : kUtmSouthFalseNorthing_m) {}

void MapProjection::enu_vertical(double latitude_deg, double longitude_deg, std::array<double, 3>& base_m, std::array<double, 3>& up) const {
  std::vector<double> rotation(9);  // row-major: map frame = rotation * (the point's east, north, up)
  local_.Forward(latitude_deg, longitude_deg, 0.0, base_m[0], base_m[1], base_m[2], rotation);
  up = {rotation[2], rotation[5], rotation[8]};
}

void MapProjection::utm_from_geodetic(double latitude_deg, double longitude_deg, double& easting_m, double& northing_m) const {
  // TransverseMercator::UTM() carries UTM's scale factor 0.9996; the false origin is added here.
  GeographicLib::TransverseMercator::UTM().Forward(central_meridian_deg_, latitude_deg, longitude_deg, easting_m, northing_m);
  easting_m += kUtmFalseEasting_m;
  northing_m += false_northing_m_;
}

void MapProjection::geodetic_from_utm(double easting_m, double northing_m, double& latitude_deg, double& longitude_deg) const {
  GeographicLib::TransverseMercator::UTM().Reverse(central_meridian_deg_, easting_m - kUtmFalseEasting_m,
                                                   northing_m - false_northing_m_, latitude_deg, longitude_deg);
}

}  // namespace strata::mapper::exporting

#pragma once
// The conversions every georeferenced export needs, for one map: the map frame (local ENU at the
// anchor, GeographicLib::LocalCartesian) to and from WGS84, and WGS84 to and from the UTM grid of the
// anchor's zone and hemisphere, extended across zone and equator boundaries (a map never switches
// zone halfway). Export time only: GeographicLib may be slow, never wrong.
#include <array>

#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/TransverseMercator.hpp>

#include "strata/mapper/geodetic_anchor.hpp"

namespace strata::mapper::exporting {

struct Geodetic {
  double latitude_deg = 0.0, longitude_deg = 0.0, height_m = 0.0;
};

class MapProjection {
 public:
  explicit MapProjection(const MapGeoreference& georeference);

  void enu_from_geodetic(const Geodetic& g, double& x_m, double& y_m, double& z_m) const {
    local_.Forward(g.latitude_deg, g.longitude_deg, g.height_m, x_m, y_m, z_m);
  }
  Geodetic geodetic_from_enu(double x_m, double y_m, double z_m) const {
    Geodetic g;
    local_.Reverse(x_m, y_m, z_m, g.latitude_deg, g.longitude_deg, g.height_m);
    return g;
  }
  // The vertical through (latitude, longitude): the map-frame point at ellipsoidal height 0 and the
  // unit normal there (LocalCartesian's rotation from that point's ENU to the map frame, its up column).
  void enu_vertical(double latitude_deg, double longitude_deg, std::array<double, 3>& base_m, std::array<double, 3>& up) const;
  void utm_from_geodetic(double latitude_deg, double longitude_deg, double& easting_m, double& northing_m) const;
  void geodetic_from_utm(double easting_m, double northing_m, double& latitude_deg, double& longitude_deg) const;

  const MapGeoreference& georeference() const { return georeference_; }

 private:
  MapGeoreference georeference_;
  GeographicLib::LocalCartesian local_;
  double central_meridian_deg_ = 0.0;
  double false_northing_m_ = 0.0;
};

}  // namespace strata::mapper::exporting

#pragma once
// Where a map's local frame sits on the Earth: the map frame (x east, y north, z up) is the local
// East-North-Up frame tangent to the WGS84 ellipsoid at the anchor, the frame of GeographicLib's
// LocalCartesian at that origin (the estimator's LocalGeodeticFrame). The UTM zone and hemisphere
// that georeferenced exports are written in follow from the anchor, so a map has one projected CRS.
#include "strata/core/status.hpp"

namespace strata::mapper {

// WGS84 latitude and longitude in degrees, height above the ellipsoid (not the geoid) in metres.
struct GeodeticAnchor {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;
  friend bool operator==(const GeodeticAnchor&, const GeodeticAnchor&) = default;
};

struct MapGeoreference {
  GeodeticAnchor anchor;
  int utm_zone = 0;       // 1..60, GeographicLib's standard zone (Norway and Svalbard exceptions included)
  bool utm_north = true;  // the anchor's hemisphere
  int epsg() const { return (utm_north ? 32600 : 32700) + utm_zone; }  // WGS 84 / UTM zone zzN or zzS
};

// Fails (invalid_argument) on a non-finite value, |longitude| > 180 deg, or a latitude outside UTM's
// [-80, 84) deg, naming the value.
core::InitResult<MapGeoreference> georeference_of(const GeodeticAnchor& anchor);

}  // namespace strata::mapper

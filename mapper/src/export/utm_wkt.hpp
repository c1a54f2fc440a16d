#pragma once
// The OGC WKT (version 1, the dialect LAS 1.4 names; not ESRI's) of WGS 84 / UTM in a map's zone and
// hemisphere, with the EPSG authority on every element, for the LAS CRS record and the mesh's .prj.
#include <string>

#include "strata/mapper/geodetic_anchor.hpp"

namespace strata::mapper::exporting {

std::string utm_wkt(const MapGeoreference& georeference);

}  // namespace strata::mapper::exporting

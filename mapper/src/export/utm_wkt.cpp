#include "utm_wkt.hpp"

#include <cstdio>

namespace strata::mapper::exporting {

std::string utm_wkt(const MapGeoreference& georeference) {
  const int central_meridian_deg = 6 * georeference.utm_zone - 183;
  const int false_northing_m = georeference.utm_north ? 0 : 10000000;
  char wkt[1024];
  std::snprintf(wkt, sizeof wkt,
                "PROJCS[\"WGS 84 / UTM zone %d%c\","
                "GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563,AUTHORITY[\"EPSG\",\"7030\"]],"
                "AUTHORITY[\"EPSG\",\"6326\"]],PRIMEM[\"Greenwich\",0,AUTHORITY[\"EPSG\",\"8901\"]],"
                "UNIT[\"degree\",0.0174532925199433,AUTHORITY[\"EPSG\",\"9122\"]],AUTHORITY[\"EPSG\",\"4326\"]],"
                "PROJECTION[\"Transverse_Mercator\"],PARAMETER[\"latitude_of_origin\",0],PARAMETER[\"central_meridian\",%d],"
                "PARAMETER[\"scale_factor\",0.9996],PARAMETER[\"false_easting\",500000],PARAMETER[\"false_northing\",%d],"
                "UNIT[\"metre\",1,AUTHORITY[\"EPSG\",\"9001\"]],AXIS[\"Easting\",EAST],AXIS[\"Northing\",NORTH],"
                "AUTHORITY[\"EPSG\",\"%d\"]]",
                georeference.utm_zone, georeference.utm_north ? 'N' : 'S', central_meridian_deg, false_northing_m, georeference.epsg());
  return wkt;
}

}  // namespace strata::mapper::exporting

# estimator/geo: the local ENU frame on WGS84 with UTM outputs (GeographicLib), and the georeference
# that fits the local estimate to GNSS.
list(APPEND STRATA_ESTIMATOR_SOURCES
  src/geo/georeference.cpp
  src/geo/local_geodetic_frame.cpp)

list(APPEND STRATA_ESTIMATOR_PRIVATE_DEPS strata::geographiclib)  # cmake/StrataGeographicLib.cmake

# The map's geodetic anchor and the GIS exports (GeoTIFF/COG, XYZ tiles, MBTiles).
# The anchor test needs no tools: it also runs under qemu (where the exports report that the build has no GDAL).
strata_add_test(mapper_export_anchor_test SOURCES export_anchor_test.cpp DEPS strata::mapper PORTABLE)

# The GIS exports read back by independent tools: gdalinfo and GDAL's COG validator (python3-gdal),
# geotiff.js (tests/js, `npm ci --prefix tests/js`), SQLite and GDAL's PNG decoder. Build machine only;
# not added where the mapper was built without GDAL. A missing tool skips the test and says which.
get_property(strata_mapper_has_gdal GLOBAL PROPERTY STRATA_MAPPER_HAS_GDAL)
if(strata_mapper_has_gdal)
  find_program(STRATA_NODE_EXECUTABLE node)
  # Debian's python3, which has python3-gdal's bindings (a pyenv python on PATH would not).
  find_program(STRATA_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  set(strata_export_test_definitions
    STRATA_NODE="${STRATA_NODE_EXECUTABLE}" STRATA_JS_DIR="${PROJECT_SOURCE_DIR}/tests/js"
    STRATA_PYTHON="${STRATA_SYSTEM_PYTHON}" STRATA_MAPPER_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  strata_add_test(mapper_geotiff_export_test SOURCES geotiff_export_test.cpp
    DEPS strata::mapper strata_mapper_geographiclib DEFINITIONS ${strata_export_test_definitions})

  find_package(GDAL CONFIG QUIET)
  if(NOT GDAL_FOUND)
    find_package(GDAL QUIET)
  endif()
  find_package(SQLite3 QUIET)
  if(TARGET GDAL::GDAL AND TARGET SQLite::SQLite3)
    strata_add_test(mapper_web_tiles_export_test SOURCES web_tiles_export_test.cpp
      DEPS strata::mapper strata_mapper_geographiclib GDAL::GDAL SQLite::SQLite3)
  endif()
endif()

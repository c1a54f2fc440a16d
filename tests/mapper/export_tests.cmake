# The map's geodetic anchor and the GIS exports (GeoTIFF/COG, XYZ tiles, MBTiles).
# The anchor test needs no tools: it also runs under qemu (where the exports report that the build has no GDAL).
strata_add_test(mapper_export_anchor_test SOURCES export_anchor_test.cpp DEPS strata::mapper PORTABLE)

# The LAS export read back by an independent reader (export_check_las.py: Python's struct and numpy, and
# GDAL's OSR for the CRS record), build machine only; it skips, saying why, where those are missing.
# Debian's python3, which has python3-gdal's bindings (a pyenv python on PATH would not).
find_program(STRATA_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(STRATA_NODE_EXECUTABLE node)
set(strata_export_test_definitions
  STRATA_NODE="${STRATA_NODE_EXECUTABLE}" STRATA_JS_DIR="${PROJECT_SOURCE_DIR}/tests/js"
  STRATA_PYTHON="${STRATA_SYSTEM_PYTHON}" STRATA_MAPPER_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
strata_add_test(mapper_las_export_test SOURCES las_export_test.cpp
  DEPS strata::mapper strata::geographiclib DEFINITIONS ${strata_export_test_definitions})

# The GIS exports read back by independent tools: gdalinfo and GDAL's COG validator (python3-gdal),
# geotiff.js (tests/js, `npm ci --prefix tests/js`), SQLite and GDAL's PNG decoder. Build machine only;
# not added where the mapper was built without GDAL. A missing tool skips the test and says which.
get_property(strata_mapper_has_gdal GLOBAL PROPERTY STRATA_MAPPER_HAS_GDAL)
if(strata_mapper_has_gdal)
  strata_add_test(mapper_geotiff_export_test SOURCES geotiff_export_test.cpp
    DEPS strata::mapper strata::geographiclib DEFINITIONS ${strata_export_test_definitions})

  # The textured mesh, checked by export_check_obj.py (the OBJ parsed in Python, its PNG through GDAL).
  strata_add_test(mapper_mesh_export_test SOURCES mesh_export_test.cpp
    DEPS strata::mapper strata::geographiclib DEFINITIONS ${strata_export_test_definitions})

  # The resampling exports' speed: the per-pixel exact transform (the baseline) against interpolated
  # verticals, and whole GeoTIFF and XYZ exports.
  strata_add_benchmark(bench_mapper_export SOURCES bench_mapper_export.cpp DEPS strata::mapper strata::geographiclib)
  if(TARGET bench_mapper_export)
    target_include_directories(bench_mapper_export PRIVATE ${PROJECT_SOURCE_DIR}/mapper/src/export)
  endif()

  find_package(GDAL CONFIG QUIET)
  if(NOT GDAL_FOUND)
    find_package(GDAL QUIET)
  endif()
  find_package(SQLite3 QUIET)
  if(TARGET GDAL::GDAL AND TARGET SQLite::SQLite3)
    strata_add_test(mapper_web_tiles_export_test SOURCES web_tiles_export_test.cpp
      DEPS strata::mapper strata::geographiclib GDAL::GDAL SQLite::SQLite3)
  endif()
endif()

# The mesh export's greedy-insertion Delaunay triangulation, by brute force (no tools: also under qemu).
strata_add_test(mapper_terrain_triangulation_test SOURCES terrain_triangulation_test.cpp
  DEPS strata::mapper INCLUDES ${PROJECT_SOURCE_DIR}/mapper/src/export PORTABLE)

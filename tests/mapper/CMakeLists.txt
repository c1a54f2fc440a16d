strata_add_test(mapper_grid_test SOURCES grid_geometry_test.cpp ray_traversal_test.cpp elevation_fusion_test.cpp
                DEPS strata::mapper PORTABLE)
# The per-frame DSM of the survey pipeline (inverse-distance weighting into the tile map).
strata_add_test(mapper_surface_test SOURCES surface_interpolation_test.cpp DEPS strata::mapper PORTABLE)
strata_add_test(mapper_tiles_test SOURCES tile_store_test.cpp tile_pool_test.cpp tile_map_test.cpp ortho_test.cpp map_export_test.cpp
                DEPS strata::mapper PORTABLE)
strata_add_benchmark(bench_mapper SOURCES bench_mapper.cpp DEPS strata::mapper strata::sim)
include(export_tests.cmake)
# Issue 7's memory and crash-safety checks at survey scale.
strata_add_test(mapper_long_survey_test SOURCES long_survey_test.cpp DEPS strata::mapper PORTABLE)
# fork() and SIGKILL of a mapping child: native only (under qemu-user the child never reports back).
strata_add_test(mapper_crash_restart_test SOURCES crash_restart_test.cpp DEPS strata::mapper)
# The resampling exports' interpolated verticals against GeographicLib's exact transform (no tools).
strata_add_test(mapper_block_verticals_test SOURCES block_verticals_test.cpp
  DEPS strata::mapper strata::geographiclib INCLUDES ${PROJECT_SOURCE_DIR}/mapper/src/export PORTABLE)

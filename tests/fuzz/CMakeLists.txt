# libFuzzer targets (clang only: the `fuzz` preset). Each target has a seed corpus in corpus/<name>/;
# tools/fuzz.sh runs every target for a bounded time (CI: 30 s each).
# strata_add_fuzz_target(NAME SOURCES ... DEPS ...)
function(strata_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE strata_options ${ARG_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY STRATA_FUZZ_TARGETS ${name})
endfunction()

strata_add_fuzz_target(fuzz_config SOURCES fuzz_config.cpp DEPS strata::apps)
strata_add_fuzz_target(fuzz_ubx SOURCES fuzz_ubx.cpp DEPS strata::drivers)
strata_add_fuzz_target(fuzz_rplidar_decoder SOURCES fuzz_rplidar_decoder.cpp DEPS strata::drivers)
include(gimbal_fuzz.cmake)
include(bmi055_fuzz.cmake)
include(d435i_fuzz.cmake)

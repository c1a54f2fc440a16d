# Compile options shared by every Strata target: strict warnings, no fast-math (replay must be
# bit-exact), no FP contraction differences between builds, and the chosen sanitizer.
add_library(strata_options INTERFACE)
target_compile_options(strata_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  -ffp-contract=off)
if(STRATA_WERROR)
  target_compile_options(strata_options INTERFACE -Werror)
endif()
if(STRATA_SANITIZER)
  target_compile_options(strata_options INTERFACE -fsanitize=${STRATA_SANITIZER} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(strata_options INTERFACE -fsanitize=${STRATA_SANITIZER})
  target_compile_definitions(strata_options INTERFACE STRATA_SANITIZED=1)
endif()

# strata_add_module(NAME SOURCES ... DEPS ...): one static library per module, public headers under
# <module>/include/strata/<module>/.
function(strata_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(strata_${name} STATIC ${ARG_SOURCES})
  add_library(strata::${name} ALIAS strata_${name})
  target_include_directories(strata_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(strata_${name} PUBLIC strata_options ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

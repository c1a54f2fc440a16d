cmake_minimum_required(VERSION 3.25)
project(strata VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Onboard real-time mapping daemon for UAVs")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STRATA_BUILD_TESTS "Build the unit tests" ON)
option(STRATA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(STRATA_WERROR "Treat warnings as errors" ON)
option(STRATA_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
set(STRATA_SANITIZER "" CACHE STRING "Sanitizer build: '', 'address,undefined' or 'thread'")

# A system daemon: installs under /usr with its configs in /etc unless told otherwise.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()
include(GNUInstallDirs)
include(cmake/StrataOptions.cmake)
include(cmake/StrataGeographicLib.cmake)

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(estimator)
add_subdirectory(mapper)
add_subdirectory(sim)
add_subdirectory(rtos_sim)
add_subdirectory(apps)

if(STRATA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(STRATA_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
  get_property(fuzz_targets GLOBAL PROPERTY STRATA_FUZZ_TARGETS)
  string(REPLACE ";" "\n" fuzz_list "${fuzz_targets}")
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${fuzz_list}\n")
endif()

include(cmake/StrataPackaging.cmake)

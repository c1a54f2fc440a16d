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
set(STRATA_SANITIZER "" CACHE STRING "Sanitizer build: '', 'address,undefined' or 'thread'")

include(GNUInstallDirs)
include(cmake/StrataOptions.cmake)

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(rtos_sim)
add_subdirectory(apps)

if(STRATA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

include(cmake/StrataPackaging.cmake)

# GeographicLib (WGS84, local ENU, UTM), one imported target for every module that uses it:
# strata::geographiclib. Debian's libgeographiclib-dev is single-architecture: as for yaml-cpp
# (apps/CMakeLists.txt), the cross build uses the native headers, which do not depend on the
# architecture, and the arm64 runtime library (libgeographiclib23:arm64).
if(CMAKE_CROSSCOMPILING)
  find_library(STRATA_GEOGRAPHICLIB_RUNTIME NAMES libGeographicLib.so.23 REQUIRED
               PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
  # Only the GeographicLib headers: -I/usr/include would put the build machine's libc headers first.
  set(strata_geographiclib_include ${CMAKE_BINARY_DIR}/cross-include-geographiclib)
  file(MAKE_DIRECTORY ${strata_geographiclib_include})
  if(NOT EXISTS ${strata_geographiclib_include}/GeographicLib)
    file(CREATE_LINK /usr/include/GeographicLib ${strata_geographiclib_include}/GeographicLib SYMBOLIC)
  endif()
else()
  list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
  find_package(GeographicLib REQUIRED)
  set(STRATA_GEOGRAPHICLIB_RUNTIME ${GeographicLib_LIBRARIES})
  set(strata_geographiclib_include ${GeographicLib_INCLUDE_DIRS})
endif()
add_library(strata_geographiclib UNKNOWN IMPORTED GLOBAL)
set_target_properties(strata_geographiclib PROPERTIES IMPORTED_LOCATION ${STRATA_GEOGRAPHICLIB_RUNTIME}
                                                      INTERFACE_INCLUDE_DIRECTORIES ${strata_geographiclib_include})
add_library(strata::geographiclib ALIAS strata_geographiclib)

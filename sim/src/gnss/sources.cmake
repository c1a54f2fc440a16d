list(APPEND STRATA_SIM_GNSS_SOURCES src/gnss/ubx_gnss_emulator.cpp)

# Scene mode converts the local ENU frame to WGS84 with GeographicLib, found as estimator/ finds it
# (estimator/src/geo/sources.cmake); the imported target is directory-scoped, so sim declares its own.
if(CMAKE_CROSSCOMPILING)
  find_library(STRATA_SIM_GEOGRAPHICLIB_RUNTIME NAMES libGeographicLib.so.23 REQUIRED
               PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
  set(strata_sim_geographiclib_include ${CMAKE_BINARY_DIR}/cross-include-sim)
  file(MAKE_DIRECTORY ${strata_sim_geographiclib_include})
  file(CREATE_LINK /usr/include/GeographicLib ${strata_sim_geographiclib_include}/GeographicLib SYMBOLIC)
else()
  list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
  find_package(GeographicLib REQUIRED)
  set(STRATA_SIM_GEOGRAPHICLIB_RUNTIME ${GeographicLib_LIBRARIES})
  set(strata_sim_geographiclib_include ${GeographicLib_INCLUDE_DIRS})
endif()
add_library(strata_sim_geographiclib UNKNOWN IMPORTED)
set_target_properties(strata_sim_geographiclib PROPERTIES IMPORTED_LOCATION ${STRATA_SIM_GEOGRAPHICLIB_RUNTIME}
                                                          INTERFACE_INCLUDE_DIRECTORIES ${strata_sim_geographiclib_include})
list(APPEND STRATA_SIM_PRIVATE_DEPS strata_sim_geographiclib)

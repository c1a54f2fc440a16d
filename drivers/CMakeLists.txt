# drivers: device protocols over the hal interfaces, publishing typed, timestamped samples.
# Each device's sources are listed in src/<device>/sources.cmake.
include(src/bmi055/sources.cmake)
include(src/d435i/sources.cmake)
include(src/gimbal/sources.cmake)
include(src/gnss/sources.cmake)
include(src/rplidar/sources.cmake)
strata_add_module(drivers
  SOURCES ${STRATA_DRIVERS_BMI055_SOURCES} ${STRATA_DRIVERS_D435I_SOURCES} ${STRATA_DRIVERS_GIMBAL_SOURCES} ${STRATA_DRIVERS_GNSS_SOURCES} ${STRATA_DRIVERS_RPLIDAR_SOURCES}
  DEPS strata::hal strata::core)

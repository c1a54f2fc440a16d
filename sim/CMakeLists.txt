# sim: world and sensor models behind the software HAL (device emulators).
# Each emulator's sources are listed in src/<device>/sources.cmake.
set(STRATA_SIM_PRIVATE_DEPS "")
include(src/bmi055/sources.cmake)
include(src/camera/sources.cmake)
include(src/d435i/sources.cmake)
include(src/gimbal/sources.cmake)
include(src/gnss/sources.cmake)
include(src/rplidar/sources.cmake)
include(src/scene/sources.cmake)
include(src/trajectory/sources.cmake)
include(src/world/sources.cmake)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
strata_add_module(sim
  SOURCES ${STRATA_SIM_BMI055_SOURCES} ${STRATA_SIM_CAMERA_SOURCES} ${STRATA_SIM_D435I_SOURCES} ${STRATA_SIM_GIMBAL_SOURCES} ${STRATA_SIM_GNSS_SOURCES} ${STRATA_SIM_RPLIDAR_SOURCES}
          ${STRATA_SIM_SCENE_SOURCES}
          ${STRATA_SIM_TRAJECTORY_SOURCES} ${STRATA_SIM_WORLD_SOURCES}
  DEPS strata::hal strata::core Eigen3::Eigen
  PRIVATE_DEPS ${STRATA_SIM_PRIVATE_DEPS})

# apps: the stratad daemon, the strata CLI, and the library both are built on (strata_apps).
find_package(yaml-cpp CONFIG QUIET)
if(NOT yaml-cpp_FOUND AND CMAKE_CROSSCOMPILING)
  # Debian's libyaml-cpp-dev cannot be installed for two architectures at once. Its headers are the same
  # on every architecture, so the cross build uses the native headers and the target's runtime library
  # (libyaml-cpp0.7:arm64).
  find_library(STRATA_YAML_CPP_RUNTIME NAMES libyaml-cpp.so.0.7 REQUIRED
               PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH)
  # Only the yaml-cpp headers: -I/usr/include would put the build machine's libc headers first.
  set(yaml_cpp_include ${CMAKE_BINARY_DIR}/cross-include)
  file(MAKE_DIRECTORY ${yaml_cpp_include})
  file(CREATE_LINK /usr/include/yaml-cpp ${yaml_cpp_include}/yaml-cpp SYMBOLIC)
  add_library(yaml-cpp UNKNOWN IMPORTED)
  set_target_properties(yaml-cpp PROPERTIES IMPORTED_LOCATION ${STRATA_YAML_CPP_RUNTIME}
                                            INTERFACE_INCLUDE_DIRECTORIES ${yaml_cpp_include})
elseif(NOT yaml-cpp_FOUND)
  message(FATAL_ERROR "yaml-cpp not found: run tools/install-deps.sh")
endif()
configure_file(include/strata/apps/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/strata/apps/version.hpp @ONLY)

strata_add_module(apps
  SOURCES
    src/config.cpp
    src/daemon.cpp
    src/device_io.cpp
    src/device_registry.cpp
    src/map_evaluation.cpp
    src/map_exports.cpp
    src/mapping/mapping_task.cpp
    src/mapping/pose_history.cpp
    src/mount_config.cpp
    src/devices/bmi055_device.cpp
    src/devices/d435i_device.cpp
    src/devices/gimbal_device.cpp
    src/devices/gnss_device.cpp
    src/devices/rplidar_device.cpp
    src/pty_device_server.cpp
    src/health_task.cpp
    src/record_info.cpp
    src/record_messages.cpp
    src/record_slots.cpp
    src/recorder.cpp
    src/replay_session.cpp
    src/progress_bar.cpp
    src/mine_experiment.cpp
    src/navigation/depth_floor_height.cpp
    src/navigation/imu_combiner.cpp
    src/navigation/level_scan.cpp
    src/navigation/lidar_inertial_navigator.cpp
    src/navigation/navigation_task.cpp
    src/run_summary_json.cpp
    src/sim/sim_scenario.cpp
    src/sim/survey_image_plan.cpp
    src/sim/truth_task.cpp
    src/sd_notify.cpp
    src/survey/survey_image_cache.cpp
    src/survey/survey_map_builder.cpp
    src/survey/survey_pipeline.cpp
    src/survey/survey_report.cpp
    src/survey/survey_view_texturer.cpp
  DEPS strata::rtos_sim strata::mapper strata::sim strata::estimator strata::drivers strata::hal strata::core yaml-cpp)
target_include_directories(strata_apps PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
# Simulated survey image folders are encoded with OpenCV and tagged with exiv2, where the estimator's
# survey input has both (estimator/src/survey/sources.cmake; PkgConfig::EXIV2 is global).
get_property(apps_has_survey_input GLOBAL PROPERTY STRATA_ESTIMATOR_HAS_SURVEY)
if(apps_has_survey_input)
  find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs)
  target_sources(strata_apps PRIVATE src/sim/survey_image_writer.cpp src/survey/survey_jpeg.cpp)
  target_link_libraries(strata_apps PRIVATE PkgConfig::EXIV2 opencv_core opencv_imgproc opencv_imgcodecs)
else()
  target_sources(strata_apps PRIVATE src/sim/survey_images_unavailable.cpp src/survey/survey_jpeg_unavailable.cpp)
endif()

add_executable(stratad stratad/main.cpp)
target_link_libraries(stratad PRIVATE strata::apps)

add_executable(strata strata/main.cpp strata/commands.cpp strata/cmd_version.cpp strata/cmd_config.cpp
                      strata/cmd_run.cpp strata/cmd_devsim.cpp strata/cmd_probe.cpp strata/cmd_eval.cpp
                      strata/cmd_fuse.cpp strata/cmd_record.cpp strata/cmd_replay.cpp strata/cmd_sim.cpp strata/cmd_tum.cpp strata/run_daemon.cpp strata/cmd_info.cpp strata/cmd_export.cpp strata/cmd_eval_map.cpp strata/cmd_experiment.cpp
                      strata/cmd_slam2d.cpp strata/cmd_survey.cpp strata/cmd_vio.cpp)
target_link_libraries(strata PRIVATE strata::apps strata::estimator strata::mapper)

install(TARGETS stratad strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES configs/sim-default.yaml configs/jetson.yaml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/strata)
configure_file(systemd/stratad.service.in ${CMAKE_CURRENT_BINARY_DIR}/stratad.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stratad.service DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)

# Scene mode: the emulators following a trajectory through a simulated world (docs/simulation.md).
strata_add_test(sim_scene_test
  SOURCES scene/rplidar_scene_test.cpp scene/d435i_scene_test.cpp
          scene/gnss_scene_test.cpp scene/gimbal_scene_test.cpp scene/world_camera_test.cpp
  DEPS strata::sim strata::drivers PORTABLE)
strata_add_benchmark(bench_scene SOURCES scene/bench_scene.cpp DEPS strata::sim)

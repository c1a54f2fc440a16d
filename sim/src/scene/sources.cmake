# What the scene-mode emulators share: sensor mounts on a trajectory.
list(APPEND STRATA_SIM_SCENE_SOURCES src/scene/sensor_mount.cpp)

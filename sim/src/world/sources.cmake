list(APPEND STRATA_SIM_WORLD_SOURCES
  src/world/field_albedo.cpp
  src/world/field_layout.cpp
  src/world/field_raycast.cpp
  src/world/mine_layout.cpp
  src/world/mine_fast_trace.cpp
  src/world/mine_render.cpp
  src/world/mine_render_row.cpp
  src/world/mine_trace.cpp
  src/world/room_world.cpp
  src/world/value_noise.cpp
  src/world/world.cpp)
# The mine renderer's eight-lane kernel on x86-64 (AVX2, chosen at run time; no FMA, so the same bits).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  list(APPEND STRATA_SIM_WORLD_SOURCES src/world/mine_render_row_avx2.cpp)
  set_source_files_properties(src/world/mine_render_row_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
  set_source_files_properties(src/world/mine_render_row.cpp PROPERTIES COMPILE_DEFINITIONS STRATA_MINE_AVX2_KERNEL)
endif()

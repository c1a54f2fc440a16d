list(APPEND STRATA_SIM_D435I_SOURCES src/d435i/d435i_emulator.cpp src/d435i/depth_error_model.cpp)
# The error model's eight-pixel blocks on x86-64 (AVX2, chosen at run time; no FMA, so the same counts).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  list(APPEND STRATA_SIM_D435I_SOURCES src/d435i/depth_error_model_avx2.cpp)
  set_source_files_properties(src/d435i/depth_error_model_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
  set_source_files_properties(src/d435i/depth_error_model.cpp PROPERTIES COMPILE_DEFINITIONS STRATA_D435I_AVX2_ERRORS)
endif()

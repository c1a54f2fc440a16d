strata_add_fuzz_target(fuzz_io_replay SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_io_replay.cpp DEPS strata::hal)

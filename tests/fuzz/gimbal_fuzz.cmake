strata_add_fuzz_target(fuzz_dronecan SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_dronecan.cpp DEPS strata::drivers)

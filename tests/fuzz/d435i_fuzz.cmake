strata_add_fuzz_target(fuzz_d435i SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_d435i.cpp DEPS strata::drivers)

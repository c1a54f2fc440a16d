strata_add_fuzz_target(fuzz_relations SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_relations.cpp DEPS strata::estimator)

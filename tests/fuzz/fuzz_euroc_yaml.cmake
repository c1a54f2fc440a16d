strata_add_fuzz_target(fuzz_euroc_yaml SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_euroc_yaml.cpp DEPS strata::estimator)

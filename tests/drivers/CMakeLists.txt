include(gimbal_tests.cmake)
include(gnss_tests.cmake)
include(rplidar_tests.cmake)
strata_add_benchmark(bench_decoders SOURCES bench_decoders.cpp DEPS strata::drivers)

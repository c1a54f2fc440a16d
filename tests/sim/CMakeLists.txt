include(gnss_tests.cmake)
include(rplidar_tests.cmake)

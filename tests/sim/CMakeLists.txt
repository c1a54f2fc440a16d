include(bmi055_tests.cmake)
include(gimbal_tests.cmake)
include(gnss_tests.cmake)
include(rplidar_tests.cmake)

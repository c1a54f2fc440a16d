include(linux_tests.cmake)
include(soft_tests.cmake)

# hal: bus-level interfaces (include/strata/hal/*.hpp), the Linux backend (src/linux) and the software
# backend where device emulators plug in (src/soft). Each backend lists its own sources.
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-libusb)

set(STRATA_HAL_SOURCES src/video_format.cpp)
include(src/linux/sources.cmake)
include(src/soft/sources.cmake)
include(src/io_log/sources.cmake)

strata_add_module(hal
  SOURCES ${STRATA_HAL_SOURCES}
  DEPS strata::core
  PRIVATE_DEPS PkgConfig::LIBGPIOD PkgConfig::LIBUSB PkgConfig::HIDAPI)

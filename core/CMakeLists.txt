# zstd and lz4 (the MCAP chunk codecs). The cross build links their static archives: its portable
# threaded tests are linked -static to run under qemu (tests/CMakeLists.txt), where a shared library
# cannot be linked at all, and a board then needs neither library installed. Debian's archives are
# position-independent, so they also link into the ordinary PIE programs.
if(CMAKE_CROSSCOMPILING)
  find_library(STRATA_ZSTD_ARCHIVE NAMES libzstd.a REQUIRED)
  find_library(STRATA_LZ4_ARCHIVE NAMES liblz4.a REQUIRED)
  set(STRATA_CODEC_LIBRARIES ${STRATA_ZSTD_ARCHIVE} ${STRATA_LZ4_ARCHIVE})
else()
  pkg_check_modules(LIBZSTD REQUIRED IMPORTED_TARGET libzstd)
  pkg_check_modules(LIBLZ4 REQUIRED IMPORTED_TARGET liblz4)
  set(STRATA_CODEC_LIBRARIES PkgConfig::LIBZSTD PkgConfig::LIBLZ4)
endif()

# Intel ISA-L's CRC-32 (PCLMUL/AVX-512 on x86, PMULL on arm64; 35 GB/s here against 1.4 GB/s for
# the portable slicing-by-8 code) computes MCAP's chunk CRCs when present: a replay checks every
# chunk it reads. Debian ships no static archive of it, so the cross build (static portable tests)
# keeps the portable code.
if(NOT CMAKE_CROSSCOMPILING)
  pkg_check_modules(LIBISAL QUIET IMPORTED_TARGET libisal)
endif()
if(LIBISAL_FOUND)
  list(APPEND STRATA_CODEC_LIBRARIES PkgConfig::LIBISAL)
endif()

set(STRATA_CORE_SOURCES
  src/alloc_guard.cpp
  src/buffer_pool.cpp
  src/clock.cpp
  src/clock_domain.cpp
  src/status.cpp)
include(src/mcap/sources.cmake)
include(src/cdr/sources.cmake)

strata_add_module(core
  SOURCES ${STRATA_CORE_SOURCES}
  DEPS Threads::Threads
  PRIVATE_DEPS ${STRATA_CODEC_LIBRARIES})
if(LIBISAL_FOUND)
  set_source_files_properties(src/mcap/crc32.cpp PROPERTIES COMPILE_DEFINITIONS STRATA_HAVE_ISAL=1)
endif()

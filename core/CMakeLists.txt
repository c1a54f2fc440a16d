strata_add_module(core
  SOURCES
    src/alloc_guard.cpp
    src/buffer_pool.cpp
    src/clock.cpp
    src/clock_domain.cpp
    src/status.cpp
  DEPS Threads::Threads)

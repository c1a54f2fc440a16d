# rtos_sim: the executives that run core::Task objects. SimExecutive is a deterministic discrete-event
# simulation of one fixed-priority CPU; ThreadExecutive runs the same tasks on Linux threads.
strata_add_module(rtos_sim
  SOURCES
    src/priority_map.cpp
    src/sim_executive.cpp
    src/task_spec.cpp
    src/thread_executive.cpp
    src/trace.cpp
  DEPS strata::core Threads::Threads)

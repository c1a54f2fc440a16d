# SimExecutive and the pure parts are deterministic and need no privileges: portable (qemu-aarch64).
strata_add_test(rtos_sim_sim_test
  SOURCES sim_schedule_test.cpp sim_behaviour_test.cpp sim_determinism_test.cpp parts_test.cpp
  DEPS strata::rtos_sim PORTABLE)
# ThreadExecutive on real threads; no timing assertions. Portable: threaded tests are linked
# statically in the cross build (see tests/CMakeLists.txt).
strata_add_test(rtos_sim_thread_test SOURCES thread_executive_test.cpp DEPS strata::rtos_sim
                PORTABLE LABELS concurrency)

# Replay (issue 4): a recorded run's device channels replayed through the same drivers.
strata_add_test(apps_replay_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/replay_test.cpp DEPS strata::apps PORTABLE)
# Replay speed against real time (docs/recording.md, "Replay").
strata_add_benchmark(bench_replay SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_replay.cpp DEPS strata::apps)
# The sim backend's scenario (`sim:`): emulators following one flight through one world.
strata_add_test(apps_sim_scenario_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sim_scenario_test.cpp DEPS strata::apps PORTABLE)
# The daemon's inertial navigation on a simulated field survey.
strata_add_test(apps_navigation_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/navigation_test.cpp DEPS strata::apps PORTABLE)

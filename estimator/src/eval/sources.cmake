# estimator/eval: TUM trajectories, time association, Umeyama alignment, ATE, RPE and the relations
# metric of the Freiburg benchmark (offline tools).
list(APPEND STRATA_ESTIMATOR_SOURCES
  src/eval/association.cpp
  src/eval/ate.cpp
  src/eval/error_stats.cpp
  src/eval/relations.cpp
  src/eval/rpe.cpp
  src/eval/text_records.cpp
  src/eval/tum_trajectory.cpp
  src/eval/umeyama.cpp)

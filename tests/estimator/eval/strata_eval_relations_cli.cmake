# `strata eval relations` as a user runs it: the four rows on a hand-checked estimate, JSON, skipped
# relations, and exit codes and messages for bad files and options. -DSTRATA=<emulator;>path, -DWORK=scratch dir.
file(MAKE_DIRECTORY ${WORK})
# Straight along x at 1 m/s; relations of 1 s ask for 1.1, 1.2 m and 0.9 m with no turn: errors
# 0.1, 0.2, 0.1 m -> mean 0.133333, sample std 0.057735; squared 0.01, 0.04, 0.01 -> 0.02 +- 0.017321.
# The last relation ends after the estimate and is skipped.
file(WRITE ${WORK}/est.tum "# timestamp tx ty tz qx qy qz qw\n0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n3 3 0 0 0 0 0 1\n")
file(WRITE ${WORK}/a.relations "# t1 t2 x y z roll pitch yaw\n0 1 1.1 0 0 0 0 0\n1 2 1.2 0 0 0 0 0\n1.5 2.5 0.9 0 0 0 0 0\n2.5 3.5 1 0 0 0 0 0\n")

execute_process(COMMAND ${STRATA} eval relations --est ${WORK}/est.tum --relations ${WORK}/a.relations
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "used 3 relations, skipped 1"
   OR NOT out MATCHES "abs_translational_error +0.133333 ± 0.057735 m\n"
   OR NOT out MATCHES "sqr_translational_error +0.020000 ± 0.017321 m\\^2\n"
   OR NOT out MATCHES "abs_rotational_error +0.000000 ± 0.000000 deg\n"
   OR NOT out MATCHES "sqr_rotational_error +0.000000 ± 0.000000 deg\\^2\n")
  message(FATAL_ERROR "relations text: rc ${rc}\n${out}${err}")
endif()

execute_process(COMMAND ${STRATA} eval relations --est ${WORK}/est.tum --relations ${WORK}/a.relations --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"metric\": \"relations\"" OR NOT out MATCHES "\"relation_count\": 4"
   OR NOT out MATCHES "\"used\": 3, \"skipped\": 1"
   OR NOT out MATCHES "\"translation_error_m\": {\"mean\": 0.133333333[0-9]*, \"std\": 0.05773502[0-9]*}")
  message(FATAL_ERROR "relations json: rc ${rc}\n${out}${err}")
endif()

file(WRITE ${WORK}/late.relations "10 11 1 0 0 0 0 0\n")
execute_process(COMMAND ${STRATA} eval relations --est ${WORK}/est.tum --relations ${WORK}/late.relations
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "none of the 1 relations lies inside the estimate's time span \\(0.000000000 to 3.000000000 s\\)")
  message(FATAL_ERROR "no overlap: rc ${rc}, stderr: ${err}")
endif()

file(WRITE ${WORK}/bad.relations "0 1 1 0 0 0 0 0\n1 2 1 0 0 0 0\n")
execute_process(COMMAND ${STRATA} eval relations --est ${WORK}/est.tum --relations ${WORK}/bad.relations
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "relations [^\n]*bad.relations: line 2: expected 8 numbers \\(t1 t2 x y z roll pitch yaw\\), found 7")
  message(FATAL_ERROR "bad relations: rc ${rc}, stderr: ${err}")
endif()

execute_process(COMMAND ${STRATA} eval relations --est ${WORK}/est.tum RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--est and --relations are required")
  message(FATAL_ERROR "missing --relations: rc ${rc}, stderr: ${err}")
endif()
execute_process(COMMAND ${STRATA} eval relations --est ${WORK}/est.tum --relations ${WORK}/a.relations --ref ${WORK}/est.tum
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "relations takes only --est, --relations and --json")
  message(FATAL_ERROR "relations with --ref: rc ${rc}, stderr: ${err}")
endif()
execute_process(COMMAND ${STRATA} eval ate --est ${WORK}/est.tum --ref ${WORK}/est.tum --relations ${WORK}/a.relations
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--relations applies to the relations metric only")
  message(FATAL_ERROR "ate with --relations: rc ${rc}, stderr: ${err}")
endif()

# strata tum --freiburg-odom: a repeated row is dropped, yaw becomes a quaternion about z; a bad row
# names the file and line.
file(WRITE ${WORK}/a.odom.txt "# t x y theta vx wz\n1.5 1 2 1.5707963267948966 0 0\n1.5 1 2 1.5707963267948966 0 0\n2.25 3 4 0 0 0\n")
execute_process(COMMAND ${STRATA} tum --freiburg-odom ${WORK}/a.odom.txt --out ${WORK}/a.tum RESULT_VARIABLE rc ERROR_VARIABLE err)
file(READ ${WORK}/a.tum tum)
if(NOT rc EQUAL 0 OR NOT err MATCHES "strata tum: 2 poses \\(1 duplicate rows dropped\\)"
   OR NOT tum MATCHES "\n1.500000000 1.000000000 2.000000000 0.000000000 0.000000000 0.000000000 0.707106781 0.707106781\n"
   OR NOT tum MATCHES "\n2.250000000 3.000000000 4.000000000 0.000000000 0.000000000 0.000000000 0.000000000 1.000000000\n")
  message(FATAL_ERROR "tum --freiburg-odom: rc ${rc}, stderr: ${err}\n${tum}")
endif()
file(WRITE ${WORK}/bad.odom.txt "1 0 0 0 0 0\n0.5 0 0 0 0 0\n")
execute_process(COMMAND ${STRATA} tum --freiburg-odom ${WORK}/bad.odom.txt --out ${WORK}/bad.tum RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "odometry log [^\n]*bad.odom.txt: line 2: t 0.5 is before the time of line 1")
  message(FATAL_ERROR "tum --freiburg-odom bad: rc ${rc}, stderr: ${err}")
endif()
# --laser-x: the pose of a laser 0.5 m ahead of the robot origin, which faces +y at 1.5 s.
execute_process(COMMAND ${STRATA} tum --freiburg-odom ${WORK}/a.odom.txt --laser-x 0.5 RESULT_VARIABLE rc OUTPUT_VARIABLE tum ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT tum MATCHES "\n1.500000000 1.000000000 2.500000000 0.000000000 "
   OR NOT tum MATCHES "\n2.250000000 3.500000000 4.000000000 0.000000000 ")
  message(FATAL_ERROR "tum --laser-x: rc ${rc}, stderr: ${err}\n${tum}")
endif()

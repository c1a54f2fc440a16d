# Raw wheel odometry of a Freiburg benchmark log against its relations, through the CLI: `strata tum
# --freiburg-odom` writes the odometry at its own stamps, `strata eval relations` interpolates it at the
# relation stamps. -DSTRATA=<emulator;>path, -DWORK=scratch dir, -DODOMETRY, -DRELATIONS, -DEXPECT (regex).
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${STRATA} tum --freiburg-odom ${ODOMETRY} --out ${WORK}/odometry.tum
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "strata tum --freiburg-odom ${ODOMETRY}: rc ${rc}\n${err}")
endif()
execute_process(COMMAND ${STRATA} eval relations --est ${WORK}/odometry.tum --relations ${RELATIONS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "${EXPECT}")
  message(FATAL_ERROR "strata eval relations: rc ${rc}, expected /${EXPECT}/\n${out}${err}")
endif()

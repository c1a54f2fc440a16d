# strata slam2d on the first 2 000 scans of ACES (330 s of data), scored by strata eval relations on the
# relations inside that span. -DSTRATA=<emulator;>path, -DWORK=scratch dir, -DDATA=the freiburg2d folder.
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${STRATA} slam2d --scans ${DATA}/aces.scans.txt --odom ${DATA}/aces.odom.txt --max-scans 2000
                        --out ${WORK}/aces.tum --map ${WORK}/aces.pgm
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "wrote .*aces.tum \\(2000 poses\\)")
  message(FATAL_ERROR "strata slam2d: rc ${rc}\n${out}${err}")
endif()
file(READ ${WORK}/aces.pgm header LIMIT 2 HEX)
if(NOT header STREQUAL "5035")  # "P5"
  message(FATAL_ERROR "strata slam2d --map: ${WORK}/aces.pgm is not a binary PGM")
endif()
execute_process(COMMAND ${STRATA} eval relations --est ${WORK}/aces.tum --relations ${DATA}/aces.relations
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
# Measured 0.0325 m and 0.30 deg over 296 relations (raw odometry: see freiburg-metric.md); the bounds
# leave room for floating-point differences between builds, not for a worse matcher.
if(NOT rc EQUAL 0 OR NOT out MATCHES "used 296 relations"
   OR NOT out MATCHES "abs_translational_error 0\\.03[0-9]* "
   OR NOT out MATCHES "abs_rotational_error +0\\.[23][0-9]* ")
  message(FATAL_ERROR "strata eval relations on the slam2d trajectory: rc ${rc}\n${out}${err}")
endif()

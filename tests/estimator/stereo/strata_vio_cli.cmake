# `strata vio` on the EuRoC V1_01 micro subset as a user runs it, then on a copy with bad files.
# -DSTRATA=path, -DDATA=the euroc_v101_micro folder, -DWORK=scratch dir.
# Floors and ceilings, measured on the 95 pairs with SIFT (docs/stereo.md) and set with a margin:
# matches per frame mean 503 (floor 450), min 472 (floor 400); reprojection rmse 0.209 px (ceiling
# 0.3); largest step 0.6 mm and 0.093 deg (ceilings 5 mm, 0.3 deg); ATE without alignment 1.3 mm
# (ceiling 1 cm); tilt error 0.57 deg (ceiling 1 deg, as estimator_stereo_euroc_test argues).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(ref ${DATA}/groundtruth/V1_01_easy.txt)

execute_process(COMMAND ${STRATA} vio --euroc ${DATA} --out ${WORK}/traj.tum --ref ${ref} --report ${WORK}/report.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vio: rc ${rc}\n${out}${err}")
endif()
message(STATUS "${out}")
# cam1/data.csv lists four rows past the last PNG: reported and skipped.
# (Matched up to the "; row skipped", whose semicolon would split the CMake list.)
string(REGEX MATCHALL "cam1/data.csv: line (9[7-9]|100): image [^\n;]* is missing" missing "${err}")
list(LENGTH missing missing_count)
if(NOT missing_count EQUAL 4 OR NOT out MATCHES "frames: 95 processed, 0 skipped")
  message(FATAL_ERROR "the four cam1 rows without a PNG: ${missing_count}\n${out}${err}")
endif()
if(NOT out MATCHES "stereo: ([0-9.]+) matches per frame \\(min ([0-9]+)\\), reprojection rmse ([0-9.]+) px")
  message(FATAL_ERROR "no stereo line:\n${out}")
endif()
set(mean_matches ${CMAKE_MATCH_1})
set(min_matches ${CMAKE_MATCH_2})
set(rmse_px ${CMAKE_MATCH_3})
if(min_matches LESS 400 OR mean_matches LESS 450 OR rmse_px GREATER 0.3)
  message(FATAL_ERROR "stereo figures off: mean ${mean_matches}, min ${min_matches}, rmse ${rmse_px} px")
endif()
# Standing still: every frame-to-frame motion is near identity, and no pair lacks a motion.
if(NOT out MATCHES "motion: largest frame-to-frame translation ([0-9.]+) m, rotation ([0-9.]+) deg"
   OR NOT out MATCHES ", 0 pairs without a motion")
  message(FATAL_ERROR "motion:\n${out}")
endif()
if(CMAKE_MATCH_1 GREATER 0.005 OR CMAKE_MATCH_2 GREATER 0.3)
  message(FATAL_ERROR "a frame-to-frame motion of ${CMAKE_MATCH_1} m, ${CMAKE_MATCH_2} deg on a vehicle standing still")
endif()
if(NOT out MATCHES "static init: tilt error ([0-9.]+) deg" OR CMAKE_MATCH_1 GREATER 1.0)
  message(FATAL_ERROR "tilt error:\n${out}")
endif()
file(READ ${WORK}/report.json report)
if(NOT report MATCHES "\"frames_skipped\": 0" OR NOT report MATCHES "\"rows_without_png\": 4" OR NOT report MATCHES "\"tilt_error_deg\"")
  message(FATAL_ERROR "report:\n${report}")
endif()

# The trajectory is in the ground truth's world frame: without any alignment it stays within
# centimetres of it over the 4.7 s.
execute_process(COMMAND ${STRATA} eval ate --est ${WORK}/traj.tum --ref ${ref} --align none
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "matched 95 pose pairs" OR NOT out MATCHES "translation_error.rmse +([0-9.]+) m")
  message(FATAL_ERROR "eval ate: rc ${rc}\n${out}${err}")
endif()
if(CMAKE_MATCH_1 GREATER 0.01)
  message(FATAL_ERROR "ATE without alignment ${CMAKE_MATCH_1} m")
endif()

# Bad input: a copy of the first four pairs with a corrupt left PNG, a missing PNG and a broken line.
set(bad ${WORK}/bad/mav0)
file(COPY ${DATA}/mav0/imu0 DESTINATION ${bad})
file(MAKE_DIRECTORY ${bad}/cam0/data ${bad}/cam1/data)
file(COPY ${DATA}/mav0/cam0/sensor.yaml DESTINATION ${bad}/cam0)
file(COPY ${DATA}/mav0/cam1/sensor.yaml DESTINATION ${bad}/cam1)
set(stamps 1403715273262142976 1403715273312143104 1403715273362142976 1403715273412143104)
set(csv "#timestamp [ns],filename\n")
foreach(s IN LISTS stamps)
  file(COPY ${DATA}/mav0/cam0/data/${s}.png DESTINATION ${bad}/cam0/data)
  file(COPY ${DATA}/mav0/cam1/data/${s}.png DESTINATION ${bad}/cam1/data)
  string(APPEND csv "${s},${s}.png\n")
endforeach()
file(WRITE ${bad}/cam0/data/1403715273312143104.png "\x89PNG not an image")
file(WRITE ${bad}/cam0/data.csv "${csv}1403715273462142976,1403715273462142976.png\n")
file(WRITE ${bad}/cam1/data.csv "${csv}this line is broken\n")
execute_process(COMMAND ${STRATA} vio --euroc ${WORK}/bad --out ${WORK}/bad.tum
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "frames: 3 processed, 1 skipped"
   OR NOT err MATCHES "image [^\n]*cam0/data/1403715273312143104.png: missing or not a readable image; frame skipped"
   OR NOT err MATCHES "cam0/data.csv: line 6: image [^\n]*1403715273462142976.png is missing; row skipped"
   OR NOT err MATCHES "cam1/data.csv: line 6: expected 'timestamp \\[ns\\],filename'; line skipped")
  message(FATAL_ERROR "bad input: rc ${rc}\n${out}${err}")
endif()

execute_process(COMMAND ${STRATA} vio --euroc ${WORK}/bad --out ${WORK}/x.tum --features surf RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--features must be sift, orb or akaze, got 'surf'")
  message(FATAL_ERROR "--features surf: rc ${rc}, ${err}")
endif()
execute_process(COMMAND ${STRATA} vio --euroc ${WORK}/none --out ${WORK}/x.tum RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "EuRoC folder [^\n]*none: no mav0/ with imu0/, cam0/ and cam1/")
  message(FATAL_ERROR "missing folder: rc ${rc}, ${err}")
endif()

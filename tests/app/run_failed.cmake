# End-to-end: a run that stops with a SimulationError exits with code 3,
# names the stop, writes the outputs of its last state, and still draws the
# plots of the curves written so far (time series and process curve). When
# the plots cannot be drawn, that is reported too, after the stop, and the
# exit code stays 3.
unset(ENV{DISPLAY})
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(READ ${SCENARIO} text)
# The default bed on a quarter of its footprint, compacted by the process to
# 50 bar; its contacts reach an overlap of about 1.3% of the smaller radius,
# so a limit of 1% stops the run after some 200 steps (about 10 output rows).
string(REPLACE "count: 1800" "count: 450" text "${text}")
string(REPLACE "box: {x: 160 um, y: 160 um}" "box: {x: 80 um, y: 80 um}" text "${text}")
string(REPLACE "output: {every: 200}" "output: {every: 20}" text "${text}")
# Small pictures: the default's render section, at 320 x 240 (a second
# render: key would be a duplicate key, an error).
string(REPLACE "size: [1200, 800]" "size: [320, 240]" text "${text}")
string(APPEND text "checks: {max_overlap_fraction: 0.01}\n"
                   "process:\n  compaction:\n    plate: plate\n    speed: 1 m/s\n    stages: [{pressure: 50 bar}]\n")
file(WRITE ${OUT}/failing.yaml "${text}")

execute_process(COMMAND ${CALDEM} run ${OUT}/failing.yaml --out ${OUT}/run --threads 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "a failing run exited ${rc}, not 3: ${out} ${err}")
endif()
if(NOT err MATCHES "the run stopped: runaway overlap at step")
  message(FATAL_ERROR "the stop is not reported: ${err}")
endif()
file(READ ${OUT}/run/summary.json summary)
string(JSON status GET "${summary}" status)
if(NOT status STREQUAL "failed")
  message(FATAL_ERROR "summary.json says ${status}, not failed")
endif()
file(STRINGS ${OUT}/run/timeseries.csv rows)
list(LENGTH rows nrows)
if(nrows LESS 4)
  message(FATAL_ERROR "timeseries.csv has only ${nrows} rows: the run stopped too early to test its curves")
endif()
foreach(plot kinetic_energy plate_force_z max_overlap compaction_pressure_porosity)
  set(png ${OUT}/run/plots/${plot}.png)
  if(NOT EXISTS ${png})
    message(FATAL_ERROR "missing plots/${plot}.png after the failed run; caldem said: ${out} ${err}")
  endif()
  file(READ ${png} magic LIMIT 8 HEX)
  if(NOT magic STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "plots/${plot}.png is not a PNG")
  endif()
endforeach()

# A file where the plots directory should be: the plots fail, the stop is
# still the first thing said, and the exit code is still 3.
file(MAKE_DIRECTORY ${OUT}/blocked)
file(WRITE ${OUT}/blocked/plots "not a directory")
execute_process(COMMAND ${CALDEM} run ${OUT}/failing.yaml --out ${OUT}/blocked --threads 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "a failing run whose plots fail exited ${rc}, not 3: ${err}")
endif()
if(NOT err MATCHES "the run stopped: runaway overlap.*the plots could not be drawn")
  message(FATAL_ERROR "the stop and the plot failure are not both reported, in that order: ${err}")
endif()

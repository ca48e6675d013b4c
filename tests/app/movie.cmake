# End-to-end (issue 38): movies of a run. The default run's snapshots (steps
# 0, 3000, 6000 in two views) make an MP4 and a GIF of 3 frames each that
# ffprobe decodes to the end; a run that saves its states (every 2000 steps)
# makes a movie of its 3 states, drawn with the annotation and colour bar; a
# run with neither, and a render: movie: without snapshots, are refused with
# the file and the key.
unset(ENV{DISPLAY})
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
find_program(FFPROBE ffprobe REQUIRED)

# Decodes every frame (a file that does not play fails here) and counts them.
function(expect_frames movie expected)
  if(NOT EXISTS ${movie})
    message(FATAL_ERROR "no movie ${movie}")
  endif()
  execute_process(COMMAND ${FFPROBE} -v error -count_frames -select_streams v:0
                  -show_entries stream=nb_read_frames,codec_name,width,height -of default=noprint_wrappers=1 ${movie}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE probe ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
    message(FATAL_ERROR "ffprobe cannot play ${movie} (${rc}): ${err}")
  endif()
  string(REGEX MATCH "nb_read_frames=([0-9]+)" _ "${probe}")
  if(NOT CMAKE_MATCH_1 EQUAL expected)
    message(FATAL_ERROR "${movie} has ${CMAKE_MATCH_1} frames, not ${expected}: ${probe}")
  endif()
  message(STATUS "${movie}: ${probe}")
endfunction()

execute_process(COMMAND ${CALDEM} run --out ${OUT}/default --threads 2 RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "caldem run failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${CALDEM} render ${OUT}/default --movie ${OUT}/default.mp4 --fps 5
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "caldem render --movie failed (${rc}): ${err}")
endif()
expect_frames(${OUT}/default.mp4 3)
execute_process(COMMAND ${CALDEM} render ${OUT}/default --movie ${OUT}/chains.gif --view chains
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "caldem render --movie .gif failed (${rc}): ${err}")
endif()
expect_frames(${OUT}/chains.gif 3)

# From saved states, each drawn anew: a state every 2000 steps.
file(READ ${SCENARIO} text)
string(REPLACE "output: {every: 200}" "output: {every: 200, state_every: 2000}" text "${text}")
string(REPLACE "snapshot_every: 3000" "snapshot_every: 0" text "${text}")
file(WRITE ${OUT}/with_states.yaml "${text}")
execute_process(COMMAND ${CALDEM} run ${OUT}/with_states.yaml --out ${OUT}/states --threads 2 RESULT_VARIABLE rc
                ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the run with saved states failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${CALDEM} render ${OUT}/states --movie ${OUT}/states.mp4 --color-by velocity --size 640x400
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "caldem render --movie from states failed (${rc}): ${err}")
endif()
expect_frames(${OUT}/states.mp4 3)

# Nothing to make a movie from: no states, no snapshots. The error names the
# run and the keys; no movie is written.
string(REPLACE "output: {every: 200, state_every: 2000}" "output: {every: 200}" bare "${text}")
file(WRITE ${OUT}/bare.yaml "${bare}")
execute_process(COMMAND ${CALDEM} run ${OUT}/bare.yaml --out ${OUT}/bare --threads 2 RESULT_VARIABLE rc OUTPUT_QUIET
                ERROR_QUIET)
execute_process(COMMAND ${CALDEM} render ${OUT}/bare --movie ${OUT}/bare.mp4 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "bare: nothing to make a movie from: no snapshots of view 'iso'.*render\\.snapshot_every.*output\\.state_every")
  message(FATAL_ERROR "a run without snapshots or states gave ${rc}: ${err}")
endif()
if(EXISTS ${OUT}/bare.mp4)
  message(FATAL_ERROR "a refused movie left a file")
endif()
# render: movie: without snapshots: the loader names file, line and key.
string(REPLACE "render:\n" "render:\n  movie: {fps: 5}\n" nosnap "${bare}")
file(WRITE ${OUT}/movie_without_snapshots.yaml "${nosnap}")
execute_process(COMMAND ${CALDEM} check ${OUT}/movie_without_snapshots.yaml RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 1 OR NOT err MATCHES "movie_without_snapshots\\.yaml:[0-9]+:[0-9]+: render\\.movie: a movie is made of the run's snapshots")
  message(FATAL_ERROR "render: movie: without snapshots gave ${rc}: ${err}")
endif()

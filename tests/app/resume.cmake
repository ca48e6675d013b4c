# Resume: a run stopped at a saved state and resumed from it ends in the
# stored final state of the regression case (regression.cmake), bit for bit,
# on 1 and on 2 threads; the renderer draws the saved state; a state of
# another scenario is refused by name.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(READ ${DATA}/${CASE}.yaml text)
string(REPLACE "output: {every: 1000}" "output: {every: 1000, state_every: 1700}" text "${text}")
file(WRITE ${OUT}/${CASE}.yaml "${text}")
foreach(threads 1 2)
  set(out ${OUT}/t${threads})
  execute_process(COMMAND ${CALDEM} run ${OUT}/${CASE}.yaml --out ${out}/full --threads ${threads}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "caldem run ${CASE} on ${threads} threads failed (${rc}): ${err}")
  endif()
  set(state ${out}/full/states/state_000001700.cdst)
  if(NOT EXISTS ${state})
    message(FATAL_ERROR "the run saved no state at step 1700")
  endif()
  execute_process(COMMAND ${CALDEM} run ${OUT}/${CASE}.yaml --out ${out}/resumed --threads ${threads} --resume ${state}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "caldem run --resume on ${threads} threads failed (${rc}): ${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${out}/resumed/particles_final.csv ${DATA}/${CASE}_final.csv
                  RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "${CASE} resumed at step 1700 on ${threads} threads does not end in the stored final state")
  endif()
  file(READ ${out}/resumed/summary.json summary)
  if(NOT summary MATCHES "\"resumed_at_step\": 1700")
    message(FATAL_ERROR "summary.json of the resumed run does not say where it resumed: ${summary}")
  endif()
endforeach()
# The renderer draws a saved state as the run had it.
execute_process(COMMAND ${CALDEM} render ${OUT}/t1/full/states/state_000001700.cdst --out ${OUT}/state.png
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/state.png)
  message(FATAL_ERROR "caldem render of a saved state failed (${rc}): ${err}")
endif()
file(SIZE ${OUT}/state.png png_bytes)
if(png_bytes LESS 20000)
  message(FATAL_ERROR "the picture of the saved state is suspiciously small (${png_bytes} bytes)")
endif()
# A state of another scenario (fewer particles) is refused.
string(REPLACE "count: 450" "count: 400" other "${text}")
file(WRITE ${OUT}/other.yaml "${other}")
execute_process(COMMAND ${CALDEM} run ${OUT}/other.yaml --out ${OUT}/other --resume ${OUT}/t1/full/states/state_000001700.cdst
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(rc EQUAL 0 OR NOT err MATCHES "state_000001700.cdst: the saved state does not belong to this scenario")
  message(FATAL_ERROR "resuming another scenario's state was not refused by name (${rc}): ${err}")
endif()

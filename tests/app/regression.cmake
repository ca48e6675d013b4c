# Regression: the stored final state of a short run (tests/data/CASE.yaml,
# CASE_final.csv, all digits) is reproduced bit for bit on 1 and on 2 threads.
foreach(threads 1 2)
  set(out ${OUT}/t${threads})
  file(REMOVE_RECURSE ${out})
  execute_process(COMMAND ${CALDEM} run ${DATA}/${CASE}.yaml --out ${out} --threads ${threads}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "caldem run ${CASE} on ${threads} threads failed (${rc}): ${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${out}/particles_final.csv ${DATA}/${CASE}_final.csv
                  RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "${CASE} on ${threads} threads: particles_final.csv differs from the stored "
                        "${DATA}/${CASE}_final.csv (if the change of results is intended, run "
                        "tests/data/update_regression.sh and say why in the commit)")
  endif()
endforeach()

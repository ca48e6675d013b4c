# The decomposed run (docs/parallel.md) gives the single process's bits:
# SCENARIO run by `caldem run` on 2 threads, then under mpirun on each of
# NPS ranks (one thread each); every CSV file the single process wrote
# (timeseries.csv, particles_final.csv, bonds_broken.csv, the process's
# curves) must be there and the same bytes, and summary.json must say the run was cut into that many
# ranks. Skipped (ctest's SKIP_REGULAR_EXPRESSION) when there is no mpirun.
cmake_minimum_required(VERSION 3.20)  # if(IN_LIST)
include(${CMAKE_CURRENT_LIST_DIR}/mpi_setup.cmake)
if(mpi_missing)
  return()
endif()
# Each run gets 5 min (seconds when the machine is free), so a hang names
# its rank count instead of ending in ctest's timeout.
execute_process(COMMAND ${CALDEM} run ${SCENARIO} --out ${OUT}/single --threads 2
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET TIMEOUT 300)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "caldem run ${SCENARIO} failed (${rc}): ${err}")
endif()
string(REPLACE "," ";" NPS "${NPS}")
foreach(np ${NPS})
  set(out ${OUT}/np${np})
  execute_process(COMMAND ${MPIEXEC} --oversubscribe -np ${np} ${CALDEM} run ${SCENARIO} --out ${out} --threads 1
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE log TIMEOUT 300)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mpirun -np ${np} caldem run ${SCENARIO} failed (${rc}): ${err}${log}")
  endif()
  file(GLOB files RELATIVE ${OUT}/single ${OUT}/single/*.csv)
  if(NOT "timeseries.csv" IN_LIST files OR NOT "particles_final.csv" IN_LIST files)
    message(FATAL_ERROR "the single process wrote no timeseries.csv or particles_final.csv into ${OUT}/single")
  endif()
  foreach(file ${files})
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${out}/${file} ${OUT}/single/${file}
                    RESULT_VARIABLE differ)
    if(NOT differ EQUAL 0)
      message(FATAL_ERROR "${SCENARIO} on ${np} ranks: ${file} differs from the single process's (${out})")
    endif()
  endforeach()
  file(READ ${out}/summary.json summary)
  if(np GREATER 1 AND NOT summary MATCHES "\"ranks\": ${np}")
    message(FATAL_ERROR "${SCENARIO} on ${np} ranks: summary.json does not say it ran on ${np} ranks")
  endif()
  message(STATUS "${SCENARIO}: ${np} ranks, the same bits")
endforeach()

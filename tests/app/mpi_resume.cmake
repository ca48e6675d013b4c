# A state saved by a decomposed run resumes bit for bit on any number of
# ranks and as a single process (docs/parallel.md): SCENARIO (which saves a
# state every 1000 steps) run to its end by one process, and on 2 ranks; the
# 2 ranks' state of step 1000 resumed on 1 and 3 ranks and without mpirun.
# Each resumed run's particles_final.csv and bonds_broken.csv must be the
# uninterrupted run's bytes, and its timeseries.csv the uninterrupted run's
# rows from step 1000 on.
cmake_minimum_required(VERSION 3.20)
include(${CMAKE_CURRENT_LIST_DIR}/mpi_setup.cmake)
if(mpi_missing)
  return()
endif()
function(run_caldem label)
  # 5 min each (seconds when the machine is free): a hang names its run.
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE log TIMEOUT 300)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${label} failed (${rc}): ${err}${log}")
  endif()
endfunction()
run_caldem("caldem run" ${CALDEM} run ${SCENARIO} --out ${OUT}/single --threads 2)
run_caldem("mpirun -np 2" ${MPIEXEC} --oversubscribe -np 2 ${CALDEM} run ${SCENARIO} --out ${OUT}/np2 --threads 1)
set(state ${OUT}/np2/states/state_000001000.cdst)
if(NOT EXISTS ${state})
  message(FATAL_ERROR "the run on 2 ranks saved no state of step 1000 (${state})")
endif()
# The uninterrupted rows from step 1000 on, with the header.
file(STRINGS ${OUT}/single/timeseries.csv rows)
set(expected "")
foreach(row ${rows})
  string(REGEX MATCH "^[^,]*,([^,]*)," step_field "${row}")
  set(step "${CMAKE_MATCH_1}")  # the next if(MATCHES) clears CMAKE_MATCH_1
  if(row MATCHES "^time" OR step GREATER_EQUAL 1000)
    string(APPEND expected "${row}\n")
  endif()
endforeach()
foreach(np 0 1 3)
  set(out ${OUT}/resumed${np})
  if(np EQUAL 0)
    run_caldem("caldem run --resume" ${CALDEM} run ${SCENARIO} --out ${out} --resume ${state} --threads 2)
  else()
    run_caldem("mpirun -np ${np} caldem run --resume" ${MPIEXEC} --oversubscribe -np ${np} ${CALDEM} run ${SCENARIO}
               --out ${out} --resume ${state} --threads 1)
  endif()
  foreach(file particles_final.csv bonds_broken.csv)
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${out}/${file} ${OUT}/single/${file}
                    RESULT_VARIABLE differ)
    if(NOT differ EQUAL 0)
      message(FATAL_ERROR "the 2 ranks' state resumed on ${np} ranks (0: one process): ${file} differs from the "
                          "uninterrupted run's")
    endif()
  endforeach()
  file(READ ${out}/timeseries.csv resumed)
  if(NOT resumed STREQUAL expected)
    message(FATAL_ERROR "the 2 ranks' state resumed on ${np} ranks (0: one process): timeseries.csv is not the "
                        "uninterrupted run's rows from step 1000 on")
  endif()
  message(STATUS "resumed on ${np} ranks (0: one process): the same bits")
endforeach()

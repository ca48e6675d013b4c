# What the decomposed run cannot do is refused on every rank before any step,
# with a message that names it, and nothing is written: more ranks than the
# box has cell columns, and a feature not supported yet (SCENARIO, FEATURE).
include(${CMAKE_CURRENT_LIST_DIR}/mpi_setup.cmake)
if(mpi_missing)
  return()
endif()
function(expect_refusal np scenario pattern)
  set(out ${OUT}/np${np})
  execute_process(COMMAND ${MPIEXEC} --oversubscribe -np ${np} ${CALDEM} run ${scenario} --out ${out}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE log TIMEOUT 120)
  if(rc EQUAL 0)
    message(FATAL_ERROR "mpirun -np ${np} caldem run ${scenario} ran; it should have been refused (${pattern})")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "mpirun -np ${np} caldem run ${scenario}: the refusal does not say '${pattern}': ${err}")
  endif()
  if(EXISTS ${out}/summary.json OR EXISTS ${out}/timeseries.csv)
    message(FATAL_ERROR "mpirun -np ${np} caldem run ${scenario} was refused but wrote outputs into ${out}")
  endif()
endfunction()
# The regression bed's box (80 um) has 6 cell columns of its 13 um reach.
expect_refusal(7 ${SMALL_BOX} "cannot be cut into 7 slabs")
expect_refusal(2 ${SCENARIO} "does not support [a-z ]*${FEATURE}")

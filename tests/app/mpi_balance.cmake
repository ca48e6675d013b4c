# The decomposed run's cuts follow the work (docs/parallel.md, load balance):
# SCENARIO is a cluster that drifts across the box in x; on 2 ranks of equal
# slabs one rank would hold all of it (twice the mean work). summary.json
# must say the cuts moved (recuts >= 1) and that the most loaded rank never
# held more than MOST times the mean at a rebuild. The bits are
# mpi.same_bits_drift's.
cmake_minimum_required(VERSION 3.20)
include(${CMAKE_CURRENT_LIST_DIR}/mpi_setup.cmake)
if(mpi_missing)
  return()
endif()
execute_process(COMMAND ${MPIEXEC} --oversubscribe -np 2 ${CALDEM} run ${SCENARIO} --out ${OUT} --threads 1
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE log TIMEOUT 300)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mpirun -np 2 caldem run ${SCENARIO} failed (${rc}): ${err}${log}")
endif()
file(READ ${OUT}/summary.json summary)
string(JSON recuts ERROR_VARIABLE no_recuts GET "${summary}" decomposition recuts)
string(JSON most ERROR_VARIABLE no_most GET "${summary}" decomposition most_imbalance)
if(no_recuts OR no_most)
  message(FATAL_ERROR "summary.json has no decomposition.recuts or decomposition.most_imbalance: ${summary}")
endif()
if(recuts LESS 1)
  message(FATAL_ERROR "the cuts never moved (recuts = ${recuts}) while the cluster drifted across the box")
endif()
if(most GREATER ${MOST})
  message(FATAL_ERROR "the most loaded rank held ${most} times the mean work at a rebuild, more than ${MOST}")
endif()
message(STATUS "${SCENARIO} on 2 ranks: ${recuts} re-cuts, the most loaded rank at most ${most} of the mean")

# What every mpi test script does first (included): mpi_missing is TRUE when
# there is no mpirun (the caller then prints its SKIP and returns); else
# mpirun may run as root (CI's containers) and OUT starts empty.
if(NOT MPIEXEC OR NOT EXISTS "${MPIEXEC}")
  set(mpi_missing TRUE)
  message("SKIP: no mpirun (MPIEXEC='${MPIEXEC}'); install openmpi-bin (scripts/setup.sh) to test the decomposed run")
  return()
endif()
set(mpi_missing FALSE)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
file(REMOVE_RECURSE ${OUT})

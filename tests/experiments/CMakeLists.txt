# tests/experiments: the sbb program and its run-file commands (cli/), the
# batch (batch/), MPI (mpi/), the analysis scripts (scripts/), the Slurm
# script (cluster/). The run-file library's tests are tests/runfile/.
add_subdirectory(cli)
add_subdirectory(scripts)
add_subdirectory(batch)
add_subdirectory(mpi)
add_subdirectory(cluster)

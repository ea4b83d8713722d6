# experiments/: the top layer, which nothing else includes: the sbb
# command-line program (cli/), the batch (batch/) and MPI (mpi/) code,
# experiment configurations and analysis scripts.
add_subdirectory(batch)
add_subdirectory(mpi)
add_subdirectory(cli)

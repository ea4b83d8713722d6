# experiments/: the sbb command-line program, run files (HDF5), drawing
# helpers, experiment configurations and analysis scripts.
add_subdirectory(runfile)
add_subdirectory(batch)
add_subdirectory(mpi)
add_subdirectory(cli)

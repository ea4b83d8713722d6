# tests/experiments: run files (runfile/), the sbb program (cli/) and the
# analysis scripts (scripts/), the Slurm script (cluster/).
add_subdirectory(runfile)
add_subdirectory(cli)
add_subdirectory(scripts)
add_subdirectory(batch)
add_subdirectory(mpi)
add_subdirectory(cluster)

# tests/experiments: run files (runfile/) and the sbb program (cli/).
add_subdirectory(runfile)
add_subdirectory(cli)

# tests/experiments/mpi/: one trial over MPI ranks (mpirun --oversubscribe)
# against the one-process run, and a rank that dies.
find_package(MPI REQUIRED COMPONENTS CXX)
sbb_add_test(mpi_tests SOURCES evaluation_test.cpp LIBS sbb_runfile)
target_compile_definitions(mpi_tests PRIVATE MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(mpi_tests sbb)

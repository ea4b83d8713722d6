# tests/experiments/batch/: `sbb batch` (manifest, seeds, the command as a
# user runs it, alone and over MPI ranks with mpirun --oversubscribe).
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(nlohmann_json REQUIRED)
sbb_add_test(batch_tests
  SOURCES batch_test.cpp manifest_test.cpp ${PROJECT_SOURCE_DIR}/experiments/cli/progress.cpp
  LIBS sbb_batch sbb_runfile nlohmann_json::nlohmann_json)
target_compile_definitions(batch_tests PRIVATE MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(batch_tests sbb)

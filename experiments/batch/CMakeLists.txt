# experiments/batch/: `sbb batch`, trials of experiments run as child
# processes, resumable, with a manifest (batch.toml); over MPI through the
# Transport interface (experiments/mpi/ implements it).
find_package(nlohmann_json REQUIRED)
add_library(sbb_batch
  batch.cpp batch.h
  command.cpp command.h
  coordinator.cpp coordinator.h
  local_runner.cpp local_runner.h
  manifest.cpp manifest.h
  trial_check.cpp trial_check.h
  transport.h
)
sbb_target_defaults(sbb_batch)
target_include_directories(sbb_batch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_batch
  PUBLIC sbb_core sbb_physics sbb_runfile
  PUBLIC CLI11::CLI11
  PRIVATE sbb_baseline_run tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

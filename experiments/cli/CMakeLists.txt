# experiments/cli/: the `sbb` program, and sbb_cli: what its commands over run
# files need besides the storage layer (runfile/): a run rebuilt from its file
# through the domain registry (run_setup), the evaluate, replay and export
# commands (commands), and episodes as video (video).
add_library(sbb_cli
  commands.cpp commands.h
  run_setup.cpp run_setup.h
  video.cpp video.h
)
sbb_target_defaults(sbb_cli)
target_include_directories(sbb_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_cli PUBLIC sbb_core sbb_physics sbb_runfile PRIVATE sbb_drawing)

# main.cpp: options and dispatch; cmd_<name>.cpp: one file per subcommand.
add_executable(sbb
  main.cpp subcommands.h
  cmd_batch.cpp cmd_domains.cpp cmd_evaluate.cpp cmd_export.cpp cmd_info.cpp cmd_replay.cpp
  cmd_run.cpp cmd_step.cpp cmd_world.cpp
  evaluate_points.cpp evaluate_points.h
  info.cpp info.h
  progress.cpp progress.h
  version.h ${SBB_VERSION_CPP})
add_dependencies(sbb sbb_version)
sbb_target_defaults(sbb)
target_link_libraries(sbb PRIVATE sbb_core sbb_physics sbb_runfile sbb_cli sbb_batch sbb_mpi
                      sbb_baseline_run CLI11::CLI11)
# build/bin/sbb (build/sbb is the sbb/ library's folder).
set_target_properties(sbb PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# experiments/cli/: the `sbb` program.
add_executable(sbb main.cpp evaluate_points.cpp evaluate_points.h info.cpp info.h progress.cpp
               progress.h
               version.h ${SBB_VERSION_CPP})
add_dependencies(sbb sbb_version)
sbb_target_defaults(sbb)
target_link_libraries(sbb PRIVATE sbb_core sbb_physics sbb_runfile sbb_batch sbb_mpi sbb_baseline_run
                      CLI11::CLI11)
# build/bin/sbb (build/sbb is the sbb/ library's folder).
set_target_properties(sbb PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

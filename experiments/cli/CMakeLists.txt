# experiments/cli/: the `sbb` program.
add_executable(sbb main.cpp)
sbb_target_defaults(sbb)
target_link_libraries(sbb PRIVATE sbb_core sbb_physics CLI11::CLI11)
target_compile_definitions(sbb PRIVATE SBB_VERSION="${SBB_VERSION_STRING}")

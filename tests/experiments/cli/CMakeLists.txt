# tests/experiments/cli/: the `sbb` program, run as a user runs it.
sbb_add_test(cli_tests SOURCES main_test.cpp progress_test.cpp LIBS sbb_core)
target_sources(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/experiments/cli/progress.cpp)
add_dependencies(cli_tests sbb)
# The evaluate, replay and export commands and the video (sbb_cli).
sbb_add_test(cli_commands_tests SOURCES commands_test.cpp video_test.cpp LIBS run_support sbb_cli)

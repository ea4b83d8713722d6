# tests/support/: what several test folders share: scratch folders
# (scratch.h, header only) and the run-file harness (run_support: small
# corridor experiments built as the CLI builds them, run with a run file,
# and field-by-field comparisons).
add_library(run_support STATIC run_support.cpp run_support.h scratch.h)
sbb_target_defaults(run_support)
target_link_libraries(run_support PUBLIC sbb_runfile sbb_cli sbb_physics GTest::gtest)

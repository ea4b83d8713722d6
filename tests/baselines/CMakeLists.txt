# tests/baselines: the baseline learners' tests, one file per source file.
sbb_add_test(baselines_policy_test SOURCES policy_test.cpp LIBS sbb_sarsa sbb_corridor)
sbb_add_test(sarsa_fourier_test SOURCES sarsa/fourier_test.cpp LIBS sbb_sarsa)
sbb_add_test(sarsa_tiles_test SOURCES sarsa/tiles_test.cpp LIBS sbb_sarsa)
sbb_add_test(sarsa_test SOURCES sarsa/sarsa_test.cpp LIBS sbb_sarsa sbb_corridor sbb_truck sbb_worlds)
sbb_add_test(treegp_tree_test SOURCES treegp/tree_test.cpp LIBS sbb_treegp)
sbb_add_test(treegp_test SOURCES treegp/treegp_test.cpp LIBS sbb_treegp sbb_truck sbb_corridor sbb_worlds)
sbb_add_test(baseline_commands_test SOURCES run/commands_test.cpp
             LIBS sbb_baseline_run sbb_runfile sbb_physics)
# The resume tests kill and resume the built `sbb` (experiments/cli).
target_compile_definitions(baseline_commands_test PRIVATE SBB_EXE="$<TARGET_FILE:sbb>")
add_dependencies(baseline_commands_test sbb)

# baselines/run/: the learner interface the CLI dispatches on ([learner]
# kind), the baseline run files and the baselines' run/evaluate/replay.
add_library(sbb_baseline_run
  learner.cpp learner.h
  baseline_file.cpp baseline_file.h
  commands.cpp commands.h
)
sbb_target_defaults(sbb_baseline_run)
target_include_directories(sbb_baseline_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_baseline_run PUBLIC sbb_sarsa sbb_treegp sbb_core
                      PRIVATE sbb_physics sbb_runfile)

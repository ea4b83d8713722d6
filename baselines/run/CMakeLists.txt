# baselines/run/: the learner interface the CLI dispatches on ([learner]
# kind) and the baselines' run/evaluate/replay (their run files are
# runfile/baseline_file.h).
add_library(sbb_baseline_run
  learner.cpp learner.h
  commands.cpp commands.h
)
sbb_target_defaults(sbb_baseline_run)
target_include_directories(sbb_baseline_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_baseline_run PUBLIC sbb_sarsa sbb_treegp sbb_core
                      PRIVATE sbb_physics sbb_runfile)

# bench/sbb/: the learner's benchmarks (docs/performance.md, "Learner").
sbb_add_bench(bench_learner SOURCES learner_bench.cpp LIBS sbb_core sbb_corridor)
sbb_add_bench(bench_generation SOURCES generation_bench.cpp LIBS sbb_core sbb_physics)

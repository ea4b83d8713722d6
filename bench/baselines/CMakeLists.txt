# bench/baselines: the cost of a Sarsa step against the plant step
# (docs/baselines.md, "Cost"; docs/performance.md).
sbb_add_bench(baselines_bench SOURCES sarsa_bench.cpp
              LIBS sbb_sarsa sbb_treegp sbb_pinball sbb_truck sbb_worlds)

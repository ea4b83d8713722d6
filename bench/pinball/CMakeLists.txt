# bench/pinball: steps per second of the two pinball plants on the thesis's
# maze under random actions (docs/performance.md, "Pinball").
sbb_add_bench(pinball_bench SOURCES plant_bench.cpp LIBS sbb_pinball sbb_worlds)

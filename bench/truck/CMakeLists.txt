# bench/truck: steps per second of the truck plants on the thesis world
# (docs/performance.md, "Truck").
sbb_add_bench(truck_bench SOURCES plant_bench.cpp LIBS sbb_truck sbb_worlds)

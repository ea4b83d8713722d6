# bench/runfile/: the cost of logging runs to HDF5 (figures in
# docs/performance.md, "Logging").
sbb_add_bench(runfile_bench SOURCES logging_bench.cpp LIBS sbb_runfile sbb_physics)

# bench/: Google Benchmark programs, one folder per source area. Figures and
# commands are recorded in docs/performance.md.
add_subdirectory(sbb)
add_subdirectory(pinball)
add_subdirectory(truck)
add_subdirectory(baselines)
add_subdirectory(runfile)

# bench/pinball: (benchmarks added with their sources)

# bench/truck: (benchmarks added with their sources)

# bench/sbb: (benchmarks added with their sources)

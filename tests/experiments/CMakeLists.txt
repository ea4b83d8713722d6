# tests/experiments: (tests added with their sources)

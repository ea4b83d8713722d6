# tests/worlds: (tests added with their sources)

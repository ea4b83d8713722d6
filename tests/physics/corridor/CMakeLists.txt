# tests/physics/corridor: (tests added with their sources)

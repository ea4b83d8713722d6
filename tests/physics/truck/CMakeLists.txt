# tests/physics/truck: (tests added with their sources)

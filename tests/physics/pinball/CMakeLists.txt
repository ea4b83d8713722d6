# tests/physics/pinball: (tests added with their sources)

# tests/sbb: (tests added with their sources)

# bench: (tests added with their sources)

# tests/physics/corridor: the corridor grid domain against hand-worked cases.
sbb_add_test(corridor_domain_test SOURCES corridor_domain_test.cpp LIBS sbb_corridor)

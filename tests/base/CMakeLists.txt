# tests/base/: the deterministic math (base/dmath.h).
sbb_add_test(dmath_test SOURCES dmath_test.cpp LIBS sbb_base sbb_core)

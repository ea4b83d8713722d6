# tests/base/: the deterministic math (base/dmath.h) and the file-system
# steps (base/fs.h).
sbb_add_test(dmath_test SOURCES dmath_test.cpp LIBS sbb_base sbb_core)
sbb_add_test(fs_test SOURCES fs_test.cpp LIBS sbb_base tomlplusplus::tomlplusplus)

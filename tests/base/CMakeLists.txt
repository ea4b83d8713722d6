# tests/base/: the deterministic math (base/dmath.h), the file-system steps
# (base/fs.h), the TOML reader (base/config.h), number formatting
# (base/format.h) and the random generator (base/rng.h).
sbb_add_test(dmath_test SOURCES dmath_test.cpp LIBS sbb_base sbb_core)
sbb_add_test(fs_test SOURCES fs_test.cpp LIBS sbb_base tomlplusplus::tomlplusplus)
sbb_add_test(base_tests SOURCES config_test.cpp format_test.cpp rng_test.cpp LIBS sbb_base)

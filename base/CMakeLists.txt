# base/: what every other module builds on and that knows nothing of them:
# the TOML reader with its errors (config), number formatting (format), the
# one seeded random generator (rng),
# the deterministic transcendental functions (dmath), the same bits on every
# x86-64 CPU (docs/design.md, "Determinism"), and what a run file says made
# it (provenance), and the file-system steps every writer shares (fs: lock
# files, fsync, atomic writes, temporary folders, TOML quoting).
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET sleef)
add_library(sbb_base
  config.cpp config.h
  dmath.cpp dmath.h dmath_avx.cpp dmath_avx512.cpp
  format.h
  fs.cpp fs.h
  provenance.cpp provenance.h
  rng.h
)
sbb_target_defaults(sbb_base)
target_include_directories(sbb_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_base PRIVATE PkgConfig::SLEEF tomlplusplus::tomlplusplus)
# The 4-lane wrappers only; nothing else may assume AVX.
set_source_files_properties(dmath_avx.cpp PROPERTIES COMPILE_OPTIONS "-mavx")
set_source_files_properties(dmath_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")

# tests/sbb/: one test file per learner source file.
sbb_add_test(sbb_tests
  SOURCES
    config_test.cpp
    format_test.cpp
    policy_test.cpp
    program_test.cpp
    rng_test.cpp
    run_test.cpp
    selection_test.cpp
    variation_test.cpp
  LIBS sbb_core sbb_corridor)

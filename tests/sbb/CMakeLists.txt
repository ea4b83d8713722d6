# tests/sbb/: one test file per learner source file.
sbb_add_test(sbb_tests
  SOURCES
    bid_jit_test.cpp
    estimate_test.cpp
    evaluate_test.cpp
    policy_test.cpp
    program_test.cpp
    run_config_test.cpp
    run_fixture.h
    run_test.cpp
    selection_test.cpp
    variation_test.cpp
  LIBS sbb_core sbb_corridor)
if(SBB_JIT_BUILT)
  target_compile_definitions(sbb_tests PRIVATE SBB_EXPECT_JIT=1)
endif()

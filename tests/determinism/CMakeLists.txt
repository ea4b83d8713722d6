# tests/determinism/: results that must not depend on the machine: the same
# short trials under every GLIBC_TUNABLES hwcaps setting give identical run
# files (base/dmath.h).
add_test(NAME hwcaps_identical_runs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hwcaps_test.py
          --sbb $<TARGET_FILE:sbb> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(hwcaps_identical_runs PROPERTIES TIMEOUT 600 LABELS determinism)

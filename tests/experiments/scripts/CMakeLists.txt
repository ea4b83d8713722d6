# tests/experiments/scripts/: the analysis scripts (experiments/scripts/),
# run with Debian's python3 on a batch the test makes with the built `sbb`.
add_test(NAME report_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py
          --sbb $<TARGET_FILE:sbb> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(report_test PROPERTIES TIMEOUT 600 ENVIRONMENT "MPLBACKEND=Agg")

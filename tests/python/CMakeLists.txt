# tests/python/: the Python package's tests (python/, docs/python.md), one
# file per package module, run with /usr/bin/python3 and Debian's
# python3-pytest against the package in the build tree. They pass without
# gymnasium (the local spaces); with it they check gymnasium's classes.
# They run the C++ CLI (build/bin/sbb) to compare against it.
foreach(name envs spaces runs vector video readme package)
  add_test(NAME python_${name}
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.py)
  set_tests_properties(python_${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR};SBB_SOURCE_DIR=${PROJECT_SOURCE_DIR};SBB_BINARY_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()

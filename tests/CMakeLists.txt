# tests/: GoogleTest suites, one folder per source folder, one file per
# source file.
add_subdirectory(base)
add_subdirectory(sbb)
add_subdirectory(worlds)
add_subdirectory(physics)
add_subdirectory(experiments)
add_subdirectory(docs)
add_subdirectory(soak)
add_subdirectory(determinism)
add_subdirectory(baselines)
if(SBB_PYTHON_MODULE)
  add_subdirectory(python)
endif()

# python/: the Python package sbb_testbed (docs/python.md): the pybind11
# module sbb_testbed._core over the project's own libraries (the registry's
# tasks, the run-file reader, the policy graph, the drawing code) and the
# pure-Python package around it (Gymnasium environments, spaces, run files).
#
# The build tree holds a complete, importable package:
#   PYTHONPATH=build/python /usr/bin/python3 -c "import sbb_testbed"
# and `cmake --install` copies it to SBB_PYTHON_INSTALL_DIR.
set(SBB_PY_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/sbb_testbed)

pybind11_add_module(sbb_testbed_core MODULE module.cpp)
sbb_target_defaults(sbb_testbed_core)
target_link_libraries(sbb_testbed_core PRIVATE sbb_core sbb_physics sbb_runfile sbb_cli sbb_drawing)
target_compile_definitions(sbb_testbed_core PRIVATE SBB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(sbb_testbed_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SBB_PY_PACKAGE_DIR})
# pybind11's headers are not -Wpedantic clean under -Werror with every GCC.
target_compile_options(sbb_testbed_core PRIVATE -Wno-pedantic)

# The pure-Python files, copied next to the module (configure_file re-runs
# when one changes). sbbruns.py, the analyses' run-file reader, is shared
# as sbb_testbed.sbbruns: open_run reads records through it (one code path).
set(SBB_PY_SOURCES __init__.py spaces.py envs.py runs.py vector.py)
foreach(f ${SBB_PY_SOURCES})
  configure_file(sbb_testbed/${f} ${SBB_PY_PACKAGE_DIR}/${f} COPYONLY)
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/experiments/scripts/sbbruns.py
               ${SBB_PY_PACKAGE_DIR}/sbbruns.py COPYONLY)

set(SBB_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the sbb_testbed package (relative: under the prefix)")
install(TARGETS sbb_testbed_core LIBRARY DESTINATION ${SBB_PYTHON_INSTALL_DIR}/sbb_testbed)
install(FILES ${SBB_PY_PACKAGE_DIR}/sbbruns.py DESTINATION ${SBB_PYTHON_INSTALL_DIR}/sbb_testbed)
foreach(f ${SBB_PY_SOURCES})
  install(FILES ${SBB_PY_PACKAGE_DIR}/${f} DESTINATION ${SBB_PYTHON_INSTALL_DIR}/sbb_testbed)
endforeach()
# The shipped worlds, so that an installed package has its default worlds.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/worlds/
        DESTINATION ${SBB_PYTHON_INSTALL_DIR}/sbb_testbed/worlds)

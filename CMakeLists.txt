# sbb-testbed: hierarchical Symbiotic Bid-Based GP against engine physics.
cmake_minimum_required(VERSION 3.25)
project(sbb_testbed VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SbbTarget)

option(SBB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SBB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SBB_JIT "Compile bidding programs to x86-64 machine code (xbyak); off: interpret" ON)
option(SBB_FUZZ "Build the libFuzzer targets of fuzz/ (clang; every target instrumented, ASan+UBSan)" OFF)
option(SBB_PYTHON "Build the Python package sbb_testbed (pybind11; docs/python.md)" ON)
set(SBB_SANITIZE "" CACHE STRING
    "Sanitizers every target is built with: empty, address,undefined or thread (docs/reliability.md)")
if(SBB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SBB_FUZZ=ON needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang, or use the fuzz preset")
  endif()
  if(SBB_SANITIZE STREQUAL "")
    set(SBB_SANITIZE "address,undefined" CACHE STRING "" FORCE)
  endif()
endif()

# Dependencies: Debian packages installed by .ci/setup.
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(box2d REQUIRED)
# Bullet: the double-precision build, with BT_USE_DOUBLE_PRECISION (its .pc
# file carries the define). find_package(Bullet) would find the float build.
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# The C API only: nothing uses HDF5's C++ classes (runfile/h5.h wraps the C API).
find_package(HDF5 REQUIRED COMPONENTS C)

# The Python package (python/, docs/python.md) needs pybind11 and Python's
# headers (Debian: pybind11-dev python3-dev). Without them no module is
# built, and this says why. The interpreter is /usr/bin/python3 unless
# -DPython_EXECUTABLE=... names another (another python3 may come first on
# PATH). The module links the project's static libraries, so every target
# is then compiled position-independent.
set(SBB_PYTHON_MODULE OFF)
if(SBB_PYTHON AND SBB_SANITIZE)
  # An instrumented module cannot load into an uninstrumented interpreter
  # (the sanitizer runtime must come first), so its tests could not run.
  message(STATUS "Python package sbb_testbed: NOT built in a sanitizer build (SBB_SANITIZE="
                 "${SBB_SANITIZE})")
elseif(SBB_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(SBB_PYTHON_MODULE ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    message(STATUS "Python package sbb_testbed: built for ${Python_EXECUTABLE} "
                   "(pybind11 ${pybind11_VERSION})")
  elseif(NOT Python_FOUND)
    message(STATUS "Python package sbb_testbed: NOT built: no Python 3 with its headers "
                   "(Debian: apt-get install python3-dev; or -DPython_EXECUTABLE=...)")
  else()
    message(STATUS "Python package sbb_testbed: NOT built: pybind11 not found "
                   "(Debian: apt-get install pybind11-dev)")
  endif()
endif()

# The project's version string, for run files and --version: generated at
# every build (cmake/version.cmake), so it names the commit actually built.
set(SBB_VERSION_CPP ${PROJECT_BINARY_DIR}/generated/version.cpp)
add_custom_target(sbb_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${SBB_VERSION_CPP}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${SBB_VERSION_CPP}
  COMMENT "Version string")

add_subdirectory(base)
add_subdirectory(sbb)
add_subdirectory(worlds)
add_subdirectory(physics)
add_subdirectory(baselines)
add_subdirectory(runfile)
add_subdirectory(experiments)
if(SBB_PYTHON_MODULE)
  add_subdirectory(python)
endif()

if(SBB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SBB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(SBB_FUZZ OR SBB_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()

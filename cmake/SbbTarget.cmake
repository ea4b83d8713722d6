# sbb_target_defaults(TARGET): the project's per-target settings (C++20,
# warnings as errors). No global flag edits: every target opts in here.
function(sbb_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror
                         -Wno-error=deprecated-declarations)
  # Never contract a*b+c into an FMA: a CPU with FMA and one without must
  # compute the same bits (docs/design.md, "Determinism").
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  # Sanitizer builds (SBB_SANITIZE, SBB_FUZZ; CMakePresets.json): every target
  # compiled and linked with the same -fsanitize list, errors fatal.
  if(SBB_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${SBB_SANITIZE} -fno-omit-frame-pointer
                           -fno-sanitize-recover=all -g)
    target_link_options(${target} PRIVATE -fsanitize=${SBB_SANITIZE})
  endif()
  # Coverage feedback for libFuzzer in everything the fuzz targets link.
  if(SBB_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# sbb_add_test(NAME SOURCES... LIBS ...): one GoogleTest executable, its tests
# registered with ctest one by one.
function(sbb_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  sbb_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SBB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SBB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  include(GoogleTest)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} NO_PRETTY_VALUES
                       DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# sbb_add_bench(NAME SOURCES... LIBS ...): one Google Benchmark executable.
function(sbb_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  sbb_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE SBB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

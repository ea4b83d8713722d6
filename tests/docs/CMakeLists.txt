# tests/docs/: the commands of README.md and docs/ run as written after the
# build (doc_commands_test.py says which, and how it keeps them cheap).
add_test(NAME doc_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands_test.py
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(doc_commands PROPERTIES TIMEOUT 600)

# The allowed arrows of docs/design.md ("Arrows"): every #include and every
# CMake link of the tree checked against them; and the checker itself on
# fake trees (each kind of wrong arrow must be reported, file and line).
add_test(NAME arrows
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/arrows_test.py ${PROJECT_SOURCE_DIR})
add_test(NAME arrows_selftest
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/arrows_test.py --self-test)

# No function longer than 80 lines unless a `// whole: <reason>` comment
# above it says why (function_length_test.py); and the checker itself on
# fake files (a long function must be reported, an exempt one not).
add_test(NAME function_length
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/function_length_test.py ${PROJECT_SOURCE_DIR})
add_test(NAME function_length_selftest
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/function_length_test.py --self-test)

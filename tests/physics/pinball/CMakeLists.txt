# tests/physics/pinball: one test file per source file of physics/pinball/.
# data/ holds the episodes recorded from the original Java domain
# (data/SOURCES.md).
sbb_add_test(pinball_tests
  SOURCES
    reference_plant_test.cpp
    box2d_plant_test.cpp
    pinball_task_test.cpp
    step_csv_test.cpp
    maze_drawing_test.cpp
    pinball_domain_test.cpp
  LIBS sbb_pinball sbb_worlds)
# The learner on the thesis's maze (through the registry).
sbb_add_test(pinball_learning_test SOURCES pinball_learning_test.cpp LIBS sbb_physics sbb_core)

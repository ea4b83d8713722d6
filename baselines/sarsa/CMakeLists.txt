# baselines/sarsa/: linear Sarsa(lambda) on the Fourier basis or hashed tile
# coding (thesis 4.3.2, Table 4.3).
add_library(sbb_sarsa
  fourier.cpp fourier.h
  tiles.cpp tiles.h
  sarsa.cpp sarsa.h
)
sbb_target_defaults(sbb_sarsa)
target_include_directories(sbb_sarsa PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_sarsa PUBLIC sbb_baselines sbb_core)

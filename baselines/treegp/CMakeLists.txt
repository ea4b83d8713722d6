# baselines/treegp/: Koza-style tree GP with ADFs on the truck's continuous
# steering (thesis Appendix A).
add_library(sbb_treegp
  tree.cpp tree.h
  treegp.cpp treegp.h
)
sbb_target_defaults(sbb_treegp)
target_include_directories(sbb_treegp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_treegp PUBLIC sbb_baselines sbb_core PRIVATE OpenMP::OpenMP_CXX)

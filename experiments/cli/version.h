// experiments/cli/version.h: the program's version string, "0.1.0+DESCRIBE"
// (`git describe --always --dirty` of the tree it was built from). The
// definition is generated at every build by cmake/version.cmake.
#pragma once

const char* sbb_version();

// base/provenance.h: what made a result, for run files (/provenance): the
// compiler that built this binary, the C library it runs on and the CPU it
// runs on. Together with base/dmath.h's name() and the engines' versions
// these say whether two run files can be expected to hold the same bits.
#pragma once

#include <string>

namespace base {

std::string compiler();   // "GCC 12.2.0" (or clang's)
std::string libc();       // "glibc 2.36"
std::string cpu_model();  // /proc/cpuinfo's first "model name", or "unknown"

}  // namespace base

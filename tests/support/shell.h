// tests/support/shell.h: running a command as a user would, for the tests
// that drive the built programs (sbb, mpirun, h5dump, the Python scripts):
// the command's exit code and everything it printed.
#pragma once

#include <stdio.h>
#include <sys/wait.h>

#include <array>
#include <string>

namespace sbb::testing {

struct ShellResult {
  int code = -1;       // the exit status; -1 if it did not exit (a signal) or could not start
  std::string output;  // stdout and stderr, interleaved as written
};

// Runs `command` with /bin/sh, capturing stdout and stderr (2>&1).
inline ShellResult shell(const std::string& command) {
  ShellResult r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  for (size_t n; (n = ::fread(buf.data(), 1, buf.size(), p)) > 0;) r.output.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace sbb::testing

// worlds/world_error.h: the error every world loader throws, and warnings.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace worlds {

// An invalid world file. what() reads "FILE:LINE: what was expected, what
// was found" (LINE omitted when the problem is the file as a whole).
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Formats "FILE:LINE: message" (LINE <= 0: "FILE: message").
inline std::string where(const std::string& file, int line, const std::string& message) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
}

}  // namespace worlds

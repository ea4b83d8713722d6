// tests/support/scratch.h: a test's own scratch folder. Every test that
// writes files writes them here: a fresh folder made by mkdtemp under
// $TMPDIR (std::filesystem::temp_directory_path), never a fixed name, so
// nothing an earlier run or another program left on the machine can be
// read, and nothing is left behind (removed with everything in it at
// destruction).
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace sbb::testing {

class ScratchDir {
 public:
  // `prefix` names the folder for a person looking at $TMPDIR mid-test.
  explicit ScratchDir(const std::string& prefix = "sbb-test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp " + pattern + " failed");
    path_ = buf.data();
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace sbb::testing

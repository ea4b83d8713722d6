// base/fs.cpp: see fs.h.
#include "base/fs.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace base {

namespace fs = std::filesystem;

FileLock::FileLock(std::string path, bool remove_when_released)
    : path_(std::move(path)), remove_(remove_when_released) {
  const int fd = ::open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path_ + ": cannot create: " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return;
  }
  fd_ = fd;
}

FileLock::~FileLock() {
  if (fd_ < 0) return;
  if (remove_) {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  ::close(fd_);
}

bool locked_elsewhere(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // releases our lock, if we got it
  return busy;
}

namespace {

void sync_path(const char* path, int flags) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

[[noreturn]] void fail_errno(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

void sync_file(const std::string& path) { sync_path(path.c_str(), 0); }

void sync_folder(const fs::path& path) {
  sync_path(path.empty() ? "." : path.c_str(), O_DIRECTORY);
}

void rename_durably(const std::string& from, const std::string& to) {
  sync_file(from);
  if (::rename(from.c_str(), to.c_str()) != 0) fail_errno(to + ": cannot replace it with " + from);
  sync_folder(fs::path(to).parent_path());
}

void write_file_atomically(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_CREAT | O_TRUNC | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) fail_errno(tmp + ": cannot create");
  size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      errno = err;
      fail_errno(tmp + ": write");
    }
    off += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    errno = err;
    fail_errno(tmp + ": fsync");
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail_errno(path + ": rename");
  sync_folder(fs::path(path).parent_path());  // the rename itself
}

fs::path make_temp_folder(const std::string& prefix, const fs::path& parent) {
  const fs::path in = parent.empty() ? fs::temp_directory_path() : parent;
  const std::string pattern = (in / (prefix + "XXXXXX")).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) fail_errno("cannot create a folder in " + in.string());
  return fs::path(buf.data());
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", u);
      out += esc;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace base

// base/fs.h: the file-system steps the project's writers share, each done
// once here: an exclusive lock file (flock), fsync of a file or a folder,
// writing a file atomically (a temporary beside it, fsync, rename, fsync of
// the folder), a fresh temporary folder, and quoting a string for TOML.
// Run files (runfile/run_file.h, runfile/baseline_file.h), the batch
// manifest and the commands that rebuild a run from its file all use these.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace base {

// An exclusive flock(2) on the file `path` (created if missing), tried once
// without waiting. held() says whether this process got it; the lock is
// released, and with `remove_when_released` the file removed, when the
// object goes (only if held). Throws std::runtime_error ("PATH: cannot
// create: REASON") if the file cannot be opened.
class FileLock {
 public:
  explicit FileLock(std::string path, bool remove_when_released = false);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  bool held() const { return fd_ >= 0; }  // false: another process holds it
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool remove_ = false;
  int fd_ = -1;
};

// True if some other open file description holds a flock (shared or
// exclusive) on `path`: another process's FileLock, or HDF5's shared lock
// on a file it has open. False if `path` does not exist.
bool locked_elsewhere(const std::string& path);

// fsync(2) of the file `path`, making its data durable. Best effort: a file
// that cannot be opened is skipped.
void sync_file(const std::string& path);
// fsync(2) of the folder `path` ("" = the current folder), making its
// entries (a rename, a new file) durable. Best effort, as sync_file.
void sync_folder(const std::filesystem::path& path);

// Renames the finished file `from` over `to` durably: sync_file(from), the
// rename, sync_folder of `to`'s folder. Throws std::runtime_error naming
// `to` if the rename fails.
void rename_durably(const std::string& from, const std::string& to);

// Replaces the file `path` by `text` so that `path` is at every moment the
// old or the new text: PATH.tmp written and fsync'd, renamed over PATH, the
// folder fsync'd. Throws std::runtime_error ("PATH.tmp: write: REASON").
void write_file_atomically(const std::string& path, std::string_view text);

// A fresh, empty folder `parent`/`prefix`XXXXXX (mkdtemp(3)); by default in
// the system's temporary folder (TMPDIR). The caller removes it. Throws
// std::runtime_error ("cannot create a folder in PARENT: REASON").
std::filesystem::path make_temp_folder(const std::string& prefix,
                                       const std::filesystem::path& parent = {});

// A TOML basic string holding `s`: quoted, with '"', '\\' and control
// characters escaped (TOML 1.0, "String").
std::string toml_string(std::string_view s);

}  // namespace base

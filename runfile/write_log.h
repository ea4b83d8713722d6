// runfile/write_log.h: recording the bytes HDF5 writes to a file
// during one transaction, so that the same transaction can be applied to a
// byte-identical copy of the file by writing those bytes again, without
// redoing (or recompressing) anything.
//
// RunFile keeps two copies of a run file, PATH and PATH.alt, one transaction
// apart: each transaction is made on PATH.alt (after replaying the previous
// transaction's writes onto it), which is then renamed over PATH. A
// transaction therefore costs what it writes, not the size of the file
// (run_file.h, docs/hdf5-layout.md "Crash safety").
//
// The recording is an HDF5 virtual file driver that wraps the default POSIX
// (sec2) driver: reads, writes and truncations go to a sec2 file; writes and
// truncations are also appended to a WriteLog. Files it writes are ordinary
// HDF5 files (no driver information is stored in them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runfile/h5.h"

namespace runfile {

// The writes and truncations made to one file, in order.
struct WriteLog {
  struct Op {
    uint64_t offset = 0;  // write: where; truncate: the new size
    std::string bytes;    // write: what (empty for a truncation)
    bool truncate = false;
  };
  std::vector<Op> ops;

  // Bytes written (what a replay writes).
  uint64_t bytes() const;
  // Applies every op, in order, to the file at `path` (which must be
  // byte-identical to the file the log was recorded on, before the
  // recording). Throws std::runtime_error on an I/O error.
  void replay(const std::string& path) const;
};

// Opens the existing file `path` read-write through the recording driver:
// HDF5 works on it as usual and every write and truncation is also appended
// to `*log` (which must outlive the handle). Closing the handle (h5::Handle
// ::close) writes the last metadata, also recorded.
h5::Handle open_recorded(const std::string& path, WriteLog* log);

}  // namespace runfile

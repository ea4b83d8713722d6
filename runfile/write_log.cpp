// runfile/write_log.cpp: the recording file driver and replay.
#include "runfile/write_log.h"

#include "runfile/recording_class.h"

#include <hdf5.h>
#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>


#include <cerrno>
#include <cstring>
#include <new>
#include <stdexcept>

namespace runfile {

namespace {

// --- the recording driver ---------------------------------------------------
// Every callback forwards to an inner sec2 file through HDF5's public H5FD*
// functions (as HDF5's own "multi" driver does with its member files).

struct RecordingInfo {
  WriteLog* log;
};

struct RecordingFile {
  H5FD_t pub;  // must come first: HDF5 fills it in and hands it back to us
  H5FD_t* inner;
  WriteLog* log;
};

RecordingFile* as_file(H5FD_t* f) { return reinterpret_cast<RecordingFile*>(f); }
const RecordingFile* as_file(const H5FD_t* f) { return reinterpret_cast<const RecordingFile*>(f); }

H5FD_t* rec_open(const char* name, unsigned flags, hid_t fapl, haddr_t maxaddr) {
  const auto* info = static_cast<const RecordingInfo*>(H5Pget_driver_info(fapl));
  if (!info || !info->log) return nullptr;
  hid_t inner_fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (inner_fapl < 0) return nullptr;
  hbool_t use_locks = true, ignore_disabled = true;
  H5Pget_file_locking(fapl, &use_locks, &ignore_disabled);
  H5Pset_file_locking(inner_fapl, use_locks, ignore_disabled);
  H5Pset_fapl_sec2(inner_fapl);
  H5FD_t* inner = H5FDopen(name, flags, inner_fapl, maxaddr);
  H5Pclose(inner_fapl);
  if (!inner) return nullptr;
  auto* f = new (std::nothrow) RecordingFile{};
  if (!f) {
    H5FDclose(inner);
    return nullptr;
  }
  f->inner = inner;
  f->log = info->log;
  return &f->pub;
}

herr_t rec_close(H5FD_t* file) {
  RecordingFile* f = as_file(file);
  herr_t status = H5FDclose(f->inner);
  delete f;
  return status;
}

int rec_cmp(const H5FD_t* a, const H5FD_t* b) { return H5FDcmp(as_file(a)->inner, as_file(b)->inner); }

herr_t rec_query(const H5FD_t* file, unsigned long* flags) {
  if (!file) {  // the driver's features, before any file is open: sec2's
    *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
             H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_POSIX_COMPAT_HANDLE |
             H5FD_FEAT_DEFAULT_VFD_COMPATIBLE;
    return 0;
  }
  return H5FDquery(as_file(file)->inner, flags) < 0 ? -1 : 0;
}

haddr_t rec_get_eoa(const H5FD_t* file, H5FD_mem_t type) {
  return H5FDget_eoa(const_cast<H5FD_t*>(as_file(file)->inner), type);
}

herr_t rec_set_eoa(H5FD_t* file, H5FD_mem_t type, haddr_t addr) {
  return H5FDset_eoa(as_file(file)->inner, type, addr);
}

haddr_t rec_get_eof(const H5FD_t* file, H5FD_mem_t type) {
  return H5FDget_eof(const_cast<H5FD_t*>(as_file(file)->inner), type);
}

herr_t rec_get_handle(H5FD_t* file, hid_t fapl, void** handle) {
  return H5FDget_vfd_handle(as_file(file)->inner, fapl, handle);
}

herr_t rec_read(H5FD_t* file, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size, void* buf) {
  return H5FDread(as_file(file)->inner, type, dxpl, addr, size, buf);
}

herr_t rec_write(H5FD_t* file, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size,
                 const void* buf) {
  RecordingFile* f = as_file(file);
  try {
    WriteLog::Op op;
    op.offset = addr;
    op.bytes.assign(static_cast<const char*>(buf), size);
    f->log->ops.push_back(std::move(op));
  } catch (...) {
    return -1;
  }
  return H5FDwrite(f->inner, type, dxpl, addr, size, buf);
}

herr_t rec_flush(H5FD_t* file, hid_t dxpl, hbool_t closing) {
  return H5FDflush(as_file(file)->inner, dxpl, closing);
}

herr_t rec_truncate(H5FD_t* file, hid_t dxpl, hbool_t closing) {
  RecordingFile* f = as_file(file);
  if (H5FDtruncate(f->inner, dxpl, closing) < 0) return -1;
  try {
    WriteLog::Op op;
    op.truncate = true;
    op.offset = H5FDget_eof(f->inner, H5FD_MEM_DEFAULT);
    f->log->ops.push_back(std::move(op));
  } catch (...) {
    return -1;
  }
  return 0;
}

herr_t rec_lock(H5FD_t* file, hbool_t rw) { return H5FDlock(as_file(file)->inner, rw); }
herr_t rec_unlock(H5FD_t* file) { return H5FDunlock(as_file(file)->inner); }

}  // namespace

// sec2's largest address: the largest off_t.
constexpr haddr_t kMaxAddr = (static_cast<haddr_t>(1) << (8 * sizeof(off_t) - 1)) - 1;

const RecordingCallbacks& recording_callbacks() {
  static const RecordingCallbacks c = {
      "sbb_recording", kMaxAddr,   sizeof(RecordingInfo), rec_open,     rec_close,
      rec_cmp,         rec_query,  rec_get_eoa,           rec_set_eoa,  rec_get_eof,
      rec_get_handle,  rec_read,   rec_write,             rec_flush,    rec_truncate,
      rec_lock,        rec_unlock,
  };
  return c;
}

namespace {

// The driver's id, registered with HDF5 on first use (HDF5's driver table
// is per process; the class above is a constant).
hid_t recording_driver() {
  static hid_t id = H5I_INVALID_HID;
  if (id < 0 || H5Iis_valid(id) <= 0) {
    static const H5FD_class_t cls = recording_class<H5FD_class_t>(recording_callbacks());
    id = H5FDregister(&cls);
  }
  if (id < 0) throw h5::Error("cannot register the recording file driver: " + h5::last_error());
  return id;
}

}  // namespace

uint64_t WriteLog::bytes() const {
  uint64_t n = 0;
  for (const Op& op : ops) n += op.bytes.size();
  return n;
}

void WriteLog::replay(const std::string& path) const {
  const int fd = ::open(path.c_str(), O_RDWR);
  if (fd < 0) throw std::runtime_error(path + ": cannot open for replay: " + std::strerror(errno));
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(path + ": " + what + " during replay: " + std::strerror(err));
  };
  for (const Op& op : ops) {
    if (op.truncate) {
      if (::ftruncate(fd, static_cast<off_t>(op.offset)) != 0) fail("ftruncate");
      continue;
    }
    size_t done = 0;
    while (done < op.bytes.size()) {
      ssize_t n = ::pwrite(fd, op.bytes.data() + done, op.bytes.size() - done,
                           static_cast<off_t>(op.offset + done));
      if (n < 0) {
        if (errno == EINTR) continue;
        fail("pwrite");
      }
      done += static_cast<size_t>(n);
    }
  }
  if (::close(fd) != 0) throw std::runtime_error(path + ": close after replay: " + std::strerror(errno));
}

h5::Handle open_recorded(const std::string& path, WriteLog* log) {
  h5::QuietErrors quiet;
  const hid_t driver = recording_driver();
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) throw h5::Error("file access: " + h5::last_error());
  h5::Handle owned(fapl, H5Pclose);
  const RecordingInfo info{log};
  if (H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) < 0 || H5Pset_file_locking(fapl, true, true) < 0 ||
      H5Pset_driver(fapl, driver, &info) < 0)
    throw h5::Error("file access: " + h5::last_error());
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
  if (f < 0) throw h5::Error("open " + path + ": " + h5::last_error());
  return h5::Handle(f, H5Fclose);
}

}  // namespace runfile

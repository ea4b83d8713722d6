// runfile/recording_class.h: the recording file driver's class
// (write_log.h), filled field by field by name, so that it builds against
// every HDF5 whose H5FD_class_t it meets: 1.10 (the struct as Debian 12
// ships it), 1.12 (adds `value`, the driver's number, and `del`) and 1.14
// (adds `version`, vector and selection I/O and `ctl`, and moves the struct
// to H5FDdevelop.h). Fields a version lacks are skipped at compile time;
// fields this driver does not implement stay null, which HDF5 reads as
// "not provided" (1.14 then turns vector and selection I/O into plain reads
// and writes, so every write still passes through `write`).
// tests/runfile/recording_class_test.cpp instantiates
// recording_class() with the 1.12 and 1.14 layouts of the struct.
#pragma once

#include <hdf5.h>

#if H5_VERSION_GE(1, 13, 0)
#include <H5FDdevelop.h>  // H5FD_class_t and H5FD* moved here in 1.14
#endif
#include <H5FDsec2.h>

#include <algorithm>
#include <cstddef>
#include <iterator>

namespace runfile {

// The driver's callbacks and constants (write_log.cpp).
struct RecordingCallbacks {
  const char* name;
  haddr_t maxaddr;
  size_t fapl_size;
  H5FD_t* (*open)(const char*, unsigned, hid_t, haddr_t);
  herr_t (*close)(H5FD_t*);
  int (*cmp)(const H5FD_t*, const H5FD_t*);
  herr_t (*query)(const H5FD_t*, unsigned long*);
  haddr_t (*get_eoa)(const H5FD_t*, H5FD_mem_t);
  herr_t (*set_eoa)(H5FD_t*, H5FD_mem_t, haddr_t);
  haddr_t (*get_eof)(const H5FD_t*, H5FD_mem_t);
  herr_t (*get_handle)(H5FD_t*, hid_t, void**);
  herr_t (*read)(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, size_t, void*);
  herr_t (*write)(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, size_t, const void*);
  herr_t (*flush)(H5FD_t*, hid_t, hbool_t);
  herr_t (*truncate)(H5FD_t*, hid_t, hbool_t);
  herr_t (*lock)(H5FD_t*, hbool_t);
  herr_t (*unlock)(H5FD_t*);
};
const RecordingCallbacks& recording_callbacks();

// The driver's number (1.12+): 256..511 are for drivers not registered
// with The HDF Group, as HDF5's H5FDpublic.h says.
inline constexpr int kRecordingDriverValue = 510;
// The class struct version 1.14 checks (H5FD_CLASS_VERSION there).
#if H5_VERSION_GE(1, 13, 0)
inline constexpr unsigned kRecordingClassVersion = H5FD_CLASS_VERSION;
#else
inline constexpr unsigned kRecordingClassVersion = 1;  // 1.14's H5FD_CLASS_VERSION
#endif

// A driver class of layout `Class` (H5FD_class_t of any supported HDF5)
// holding `cb`; every other field zero.
template <class Class>
Class recording_class(const RecordingCallbacks& cb) {
  Class c{};
  if constexpr (requires { c.version; }) c.version = kRecordingClassVersion;
  if constexpr (requires { c.value; }) c.value = static_cast<decltype(c.value)>(kRecordingDriverValue);
  c.name = cb.name;
  c.maxaddr = cb.maxaddr;
  c.fc_degree = H5F_CLOSE_WEAK;
  c.fapl_size = cb.fapl_size;  // driver info, copied bytewise
  c.open = cb.open;
  c.close = cb.close;
  c.cmp = cb.cmp;
  c.query = cb.query;
  c.get_eoa = cb.get_eoa;
  c.set_eoa = cb.set_eoa;
  c.get_eof = cb.get_eof;
  c.get_handle = cb.get_handle;
  c.read = cb.read;
  c.write = cb.write;
  c.flush = cb.flush;
  c.truncate = cb.truncate;
  c.lock = cb.lock;
  c.unlock = cb.unlock;
  // Free-list map: every kind of metadata shares one list, raw data another.
  const H5FD_mem_t map[H5FD_MEM_NTYPES] = H5FD_FLMAP_DICHOTOMY;
  std::copy(std::begin(map), std::end(map), std::begin(c.fl_map));
  return c;
}

}  // namespace runfile

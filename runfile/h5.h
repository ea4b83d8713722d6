// runfile/h5.h: a thin RAII layer over the HDF5 C API, just what
// run files and Minari exports need: files, groups, row-major datasets whose
// first dimension grows (chunked, optionally shuffled and deflated), strings,
// the boolean enum h5py uses for numpy bool, and attributes. Every failure
// throws h5::Error with the object's name and HDF5's innermost message;
// HDF5's own error printing is silenced while these functions run.
//
// The serial HDF5 library is not thread-safe: call these from one thread.
// The header names HDF5's types by runfile/h5_id.h's aliases, so that
// including it does not include <hdf5.h>; its users that call HDF5 too
// include <hdf5.h> themselves.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "runfile/h5_id.h"

namespace runfile::h5 {

// An HDF5 failure: "what: HDF5's innermost message".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An owned HDF5 identifier, closed (by the function matching its kind) when
// the handle goes. Move-only.
class Handle {
 public:
  Handle() = default;
  Handle(Id id, Status (*close)(Id)) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = kInvalidId; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = kInvalidId;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  Id id() const { return id_; }
  // Closes now, ignoring errors (what the destructor does).
  void reset();
  // Closes now and throws Error if closing failed (for files, whose close
  // writes the last metadata: a failure there must not pass silently).
  void close(const std::string& what);

 private:
  Id id_ = kInvalidId;
  Status (*close_)(Id) = nullptr;
};

// Silences HDF5's automatic error printing while it lives (restores the
// previous handler afterwards); the wrapper functions use one each.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  Status (*func_)(Id, void*) = nullptr;  // H5E_auto2_t
  void* data_ = nullptr;
};

// HDF5's innermost error message for the last failure on this thread ("" if
// none), e.g. "truncated file: eof = 1000, sblock->base_addr = 0, ...".
std::string last_error();

// --- files ------------------------------------------------------------------

// True if `path` is a readable HDF5 file (false for anything else, including
// a missing file).
bool is_hdf5(const std::string& path);

// Creates a new file (fails if `path` exists). Free space is tracked
// persistently, so space freed by deleting objects (an old checkpoint) is
// reused by later sessions instead of growing the file; link creation order
// is tracked (h5py lists groups in the order they were made).
Handle create_file(const std::string& path);

// Opens an existing file read-only or read-write. Closing the handle closes
// every object still open in the file (H5F_CLOSE_STRONG).
Handle open_file(const std::string& path, bool writable);

// --- groups and links -----------------------------------------------------

Handle create_group(Id loc, const std::string& name);
Handle open_group(Id loc, const std::string& name);
// True if every component of `path` ("a/b/c", relative to `loc`) exists.
bool exists(Id loc, const std::string& path);
// Removes the link `name` (the object's space is freed when nothing else
// links to it).
void unlink(Id loc, const std::string& name);
// Renames the link `from` to `to` (both relative to `loc`; `to`'s group must exist).
void move(Id loc, const std::string& from, const std::string& to);
// Names of the links in group `loc`, in creation order where tracked.
std::vector<std::string> links(Id loc);

// --- element types --------------------------------------------------------

// The memory type for C++ type T (double, float, int8_t, uint8_t, int32_t,
// int64_t, uint64_t).
template <class T>
Id native();
template <> Id native<double>();
template <> Id native<float>();
template <> Id native<int8_t>();
template <> Id native<uint8_t>();
template <> Id native<int32_t>();
template <> Id native<int64_t>();
template <> Id native<uint64_t>();

// enum (int8) {FALSE = 0, TRUE = 1}: what h5py writes for numpy bool and
// reads back as numpy bool. In memory: int8_t / uint8_t 0 or 1.
Handle bool_type();
// enum (int8) {names[0] = 0, names[1] = 1, ...}.
Handle enum_type(const std::vector<std::string>& names);
// A variable-length UTF-8 string (what write_string and write_strings
// store; h5py: ds.asstr()). In memory: one char* per element.
Handle string_type();

// --- datasets ---------------------------------------------------------------

// How a dataset is stored. Every dataset is chunked with an unlimited first
// dimension, so that any of them can be appended to.
struct Storage {
  // Rows per chunk; 0 sizes the chunk to the data written at creation
  // (for datasets written once), capped at about 1 MiB per chunk.
  Size chunk_rows = 0;
  int deflate = 0;  // gzip level 0..9 (0 = none), with the shuffle filter before it
};

// The shape of a stored dataset: rows x cols, cols = 0 for 1-D.
struct Dims {
  Size rows = 0;
  Size cols = 0;
};

// Creates dataset `name` in `loc` of `rows` x `cols` elements (cols = 0: a
// 1-D dataset of `rows`) of file and memory type `type`, filled from `data`
// (row-major; may be null when rows is 0).
void create(Id loc, const std::string& name, Id type, Size rows, Size cols,
            const void* data, const Storage& storage);
// Appends `rows` rows from `data` at the end of the dataset.
void append(Id loc, const std::string& name, Id type, const void* data, Size rows);
// Overwrites rows [first, first + count) with `data` (they must exist).
void write_rows(Id loc, const std::string& name, Id type, Size first, Size count,
                const void* data);
// Shrinks (or grows, with fill values) the dataset to `rows` rows.
void resize(Id loc, const std::string& name, Size rows);
Dims dims(Id loc, const std::string& name);
// Reads rows [first, first + count) into `out` (count x cols elements of
// memory type `type`; HDF5 converts from the stored numeric type).
void read(Id loc, const std::string& name, Id type, Size first, Size count,
          void* out);

// An open dataset, for many reads: its chunk cache stays warm between them
// (reading an episode at a time from a long log).
Handle open_dataset(Id loc, const std::string& name);
Dims dataset_dims(Id dataset);
// Reads rows [first, first + count) of an open dataset into `out` (count x
// cols elements of memory type `type`); `name` names it in errors.
void read_from(Id dataset, Id type, Size first, Size count, void* out,
               const std::string& name = "dataset");

// Typed conveniences over create/append/read for 1-D and 2-D vectors.
template <class T>
void create(Id loc, const std::string& name, const std::vector<T>& data, Size cols,
            const Storage& storage) {
  const Size rows = cols == 0 ? data.size() : data.size() / cols;
  create(loc, name, native<T>(), rows, cols, data.data(), storage);
}
template <class T>
void append(Id loc, const std::string& name, const std::vector<T>& data, Size cols) {
  const Size rows = cols == 0 ? data.size() : data.size() / cols;
  append(loc, name, native<T>(), data.data(), rows);
}
// All rows (or rows [first, first + count)) as a flat row-major vector.
template <class T>
std::vector<T> read_all(Id loc, const std::string& name) {
  Dims d = dims(loc, name);
  std::vector<T> out(d.rows * (d.cols == 0 ? 1 : d.cols));
  read(loc, name, native<T>(), 0, d.rows, out.data());
  return out;
}
template <class T>
std::vector<T> read_rows(Id loc, const std::string& name, Size first, Size count) {
  Dims d = dims(loc, name);
  std::vector<T> out(count * (d.cols == 0 ? 1 : d.cols));
  read(loc, name, native<T>(), first, count, out.data());
  return out;
}
// Booleans (stored as bool_type()), in memory as uint8_t 0/1.
void create_bools(Id loc, const std::string& name, const std::vector<uint8_t>& data,
                  const Storage& storage);
std::vector<uint8_t> read_bools(Id loc, const std::string& name, Size first,
                                Size count);

// A scalar variable-length UTF-8 string dataset (h5py: f[name].asstr()[()]).
void write_string(Id loc, const std::string& name, const std::string& text);
std::string read_string(Id loc, const std::string& name);
// A 1-D dataset of variable-length UTF-8 strings.
void write_strings(Id loc, const std::string& name, const std::vector<std::string>& items);
std::vector<std::string> read_strings(Id loc, const std::string& name);
// Rows [first, first + count) of an open 1-D dataset of them; `name` names
// it in errors.
std::vector<std::string> read_strings_from(Id dataset, Size first, Size count,
                                           const std::string& name = "dataset");

// --- attributes -------------------------------------------------------------

// Sets (replacing) attribute `name` of object `obj`.
void set_attr(Id obj, const std::string& name, int64_t value);
void set_attr(Id obj, const std::string& name, uint64_t value);
void set_attr(Id obj, const std::string& name, double value);
void set_attr(Id obj, const std::string& name, const std::string& value);
void set_attr(Id obj, const std::string& name, const char* value);
void set_attr(Id obj, const std::string& name, const std::vector<int64_t>& values);
void set_attr(Id obj, const std::string& name, const std::vector<double>& values);
void set_attr(Id obj, const std::string& name, const std::vector<std::string>& values);
// A boolean attribute (bool_type(); h5py reads numpy.bool_).
void set_bool_attr(Id obj, const std::string& name, bool value);

bool has_attr(Id obj, const std::string& name);
int64_t attr_int(Id obj, const std::string& name);
uint64_t attr_uint(Id obj, const std::string& name);
double attr_double(Id obj, const std::string& name);
std::string attr_string(Id obj, const std::string& name);
bool attr_bool(Id obj, const std::string& name);

}  // namespace runfile::h5

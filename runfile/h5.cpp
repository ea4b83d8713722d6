// runfile/h5.cpp: the HDF5 C API behind runfile::h5.
#include "runfile/h5.h"

#include <hdf5.h>

#include <cstdlib>
#include <filesystem>

#include <algorithm>
#include <cstring>
#include <type_traits>

namespace runfile::h5 {

static_assert(std::is_same_v<Id, hid_t>, "runfile/h5_id.h: h5::Id must be hid_t");
static_assert(std::is_same_v<Size, hsize_t>, "runfile/h5_id.h: h5::Size must be hsize_t");
static_assert(std::is_same_v<Status, herr_t>, "runfile/h5_id.h: h5::Status must be herr_t");
static_assert(kInvalidId == H5I_INVALID_HID, "runfile/h5_id.h: h5::kInvalidId");
static_assert(std::is_same_v<Status (*)(Id, void*), H5E_auto2_t>,
              "runfile/h5.h: QuietErrors keeps an H5E_auto2_t");

namespace {

// Throws Error("what: innermost HDF5 message") when an HDF5 call failed.
template <class T>
T check(T status, const std::string& what) {
  if (status < 0) {
    std::string detail = last_error();
    throw Error(detail.empty() ? what : what + ": " + detail);
  }
  return status;
}

herr_t take_innermost(unsigned n, const H5E_error2_t* e, void* out) {
  auto* msg = static_cast<std::string*>(out);
  if (n == 0 && e->desc) *msg = e->desc;
  return 0;
}

Handle own_space(hid_t id) { return Handle(check(id, "dataspace"), H5Sclose); }
Handle own_plist(hid_t id) { return Handle(check(id, "property list"), H5Pclose); }

// Transfer properties for every read and write: a 64 KiB type-conversion
// buffer instead of HDF5's default 1 MiB, which it allocates (zeroed) for
// every transfer that converts (strings, enums), and which dominated the
// cost of writing a new run file's small datasets.
constexpr size_t kConversionBuffer = 64 * 1024;
Handle transfer() {
  Handle dxpl = own_plist(H5Pcreate(H5P_DATASET_XFER));
  check(H5Pset_buffer(dxpl.id(), kConversionBuffer, nullptr, nullptr), "transfer properties");
  return dxpl;
}

Handle file_access() {
  Handle fapl = own_plist(H5Pcreate(H5P_FILE_ACCESS));
  check(H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG), "file access");
  // Lock while open, but work on file systems without locks (some NFS).
  check(H5Pset_file_locking(fapl.id(), true, true), "file access");
  return fapl;
}

Handle group_creation() {
  Handle gcpl = own_plist(H5Pcreate(H5P_GROUP_CREATE));
  check(H5Pset_link_creation_order(gcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "group creation");
  return gcpl;
}

// rows x cols as HDF5 dimensions (rank 1 when cols == 0).
int dims_of(hsize_t rows, hsize_t cols, hsize_t out[2]) {
  out[0] = rows;
  out[1] = cols;
  return cols == 0 ? 1 : 2;
}

Dims dims_of_dataset(hid_t ds, const std::string& name) {
  Handle space = own_space(H5Dget_space(ds));
  const int rank = check(H5Sget_simple_extent_ndims(space.id()), "dims of " + name);
  if (rank < 1 || rank > 2)
    throw Error(name + ": expected a 1-D or 2-D dataset, found rank " + std::to_string(rank));
  hsize_t d[2] = {0, 0};
  check(H5Sget_simple_extent_dims(space.id(), d, nullptr), "dims of " + name);
  return {d[0], rank == 2 ? d[1] : 0};
}

Handle open_attr(hid_t obj, const std::string& name) {
  return Handle(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "attribute " + name), H5Aclose);
}

// Creates attribute `name` (replacing any) with `count` elements (0 =
// scalar) of `type`, and writes `data`.
void write_attr(hid_t obj, const std::string& name, hid_t type, hsize_t count, bool scalar,
                const void* data) {
  const std::string what = "attribute " + name;
  if (check(H5Aexists(obj, name.c_str()), what) > 0) check(H5Adelete(obj, name.c_str()), what);
  Handle space = scalar ? own_space(H5Screate(H5S_SCALAR)) : own_space(H5Screate_simple(1, &count, nullptr));
  Handle a(check(H5Acreate2(obj, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), what),
           H5Aclose);
  check(H5Awrite(a.id(), type, data), what);
}

template <class T>
T read_scalar_attr(hid_t obj, const std::string& name, hid_t type) {
  QuietErrors quiet;
  Handle a = open_attr(obj, name);
  T v{};
  check(H5Aread(a.id(), type, &v), "attribute " + name);
  return v;
}

}  // namespace

void Handle::reset() {
  if (id_ >= 0 && close_) {
    QuietErrors quiet;
    close_(id_);
  }
  id_ = H5I_INVALID_HID;
}

void Handle::close(const std::string& what) {
  if (id_ < 0 || !close_) return;
  QuietErrors quiet;
  hid_t id = id_;
  id_ = H5I_INVALID_HID;
  check(close_(id), what);
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

std::string last_error() {
  std::string msg;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_innermost, &msg);
  return msg;
}

// --- files ------------------------------------------------------------------

bool is_hdf5(const std::string& path) {
  QuietErrors quiet;
  return H5Fis_hdf5(path.c_str()) > 0;
}

Handle create_file(const std::string& path) {
  QuietErrors quiet;
  Handle fcpl = own_plist(H5Pcreate(H5P_FILE_CREATE));
  check(H5Pset_file_space_strategy(fcpl.id(), H5F_FSPACE_STRATEGY_FSM_AGGR, true, 1),
        "file creation");
  check(H5Pset_link_creation_order(fcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "file creation");
  Handle fapl = file_access();
  return Handle(check(H5Fcreate(path.c_str(), H5F_ACC_EXCL, fcpl.id(), fapl.id()),
                      "create " + path),
                H5Fclose);
}

namespace {

// The size a truncated file should have, from HDF5's message ("truncated
// file: eof = 900000, sblock->base_addr = 0, stored_eof = 1234567"), or -1.
long long stored_eof(const std::string& detail) {
  const size_t t = detail.find("truncated file");
  const size_t s = detail.find("stored_eof = ");
  if (t == std::string::npos || s == std::string::npos) return -1;
  return std::atoll(detail.c_str() + s + 13);
}

}  // namespace

Handle open_file(const std::string& path, bool writable) {
  QuietErrors quiet;
  Handle fapl = file_access();
  const hid_t id = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl.id());
  if (id < 0) {
    // HDF5's own words for a cut file name its superblock's fields; say it
    // as a user needs it.
    const std::string detail = last_error();
    const long long expected = stored_eof(detail);
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (expected > 0 && !ec)
      throw Error(path + ": the file is truncated (" + std::to_string(size) + " of " +
                  std::to_string(expected) + " bytes): an interrupted copy or a full disk?");
    throw Error("open " + path + (detail.empty() ? "" : ": " + detail));
  }
  return Handle(id, H5Fclose);
}

// --- groups and links -------------------------------------------------------

Handle create_group(hid_t loc, const std::string& name) {
  QuietErrors quiet;
  Handle gcpl = group_creation();
  return Handle(check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT),
                      "create group " + name),
                H5Gclose);
}

Handle open_group(hid_t loc, const std::string& name) {
  QuietErrors quiet;
  return Handle(check(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "open group " + name), H5Gclose);
}

bool exists(hid_t loc, const std::string& path) {
  QuietErrors quiet;
  size_t pos = 0;
  while (pos <= path.size()) {
    size_t slash = path.find('/', pos);
    std::string prefix = path.substr(0, slash);
    if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) break;
    pos = slash + 1;
  }
  return true;
}

void unlink(hid_t loc, const std::string& name) {
  QuietErrors quiet;
  check(H5Ldelete(loc, name.c_str(), H5P_DEFAULT), "delete " + name);
}

void move(hid_t loc, const std::string& from, const std::string& to) {
  QuietErrors quiet;
  check(H5Lmove(loc, from.c_str(), loc, to.c_str(), H5P_DEFAULT, H5P_DEFAULT), "move " + from + " to " + to);
}

std::vector<std::string> links(hid_t loc) {
  QuietErrors quiet;
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  hsize_t idx = 0;
  if (H5Literate(loc, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect, &names) < 0) {
    names.clear();
    idx = 0;
    check(H5Literate(loc, H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &names), "list group");
  }
  return names;
}

// --- element types ----------------------------------------------------------

template <> hid_t native<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t native<float>() { return H5T_NATIVE_FLOAT; }
template <> hid_t native<int8_t>() { return H5T_NATIVE_INT8; }
template <> hid_t native<uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t native<int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t native<int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t native<uint64_t>() { return H5T_NATIVE_UINT64; }

Handle enum_type(const std::vector<std::string>& names) {
  QuietErrors quiet;
  Handle t(check(H5Tenum_create(H5T_NATIVE_INT8), "enum type"), H5Tclose);
  for (size_t i = 0; i < names.size(); ++i) {
    auto v = static_cast<int8_t>(i);
    check(H5Tenum_insert(t.id(), names[i].c_str(), &v), "enum type");
  }
  return t;
}

Handle bool_type() { return enum_type({"FALSE", "TRUE"}); }

Handle string_type() {
  Handle t(check(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(t.id(), H5T_VARIABLE), "string type");
  check(H5Tset_cset(t.id(), H5T_CSET_UTF8), "string type");
  return t;
}

// --- datasets ---------------------------------------------------------------

Handle open_dataset(hid_t loc, const std::string& name) {
  QuietErrors quiet;
  return Handle(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name),
                H5Dclose);
}

Dims dataset_dims(hid_t dataset) {
  QuietErrors quiet;
  return dims_of_dataset(dataset, "dataset");
}

namespace {

// Rows [first, first + count) of the open dataset `ds`, selected in its file
// space, and a memory space of their shape (none when count is 0). Throws
// if the rows are not all there.
struct RowSlab {
  Handle file_space, mem_space;
};
RowSlab select_rows(hid_t ds, hsize_t first, hsize_t count, const std::string& what) {
  Dims d = dims_of_dataset(ds, what);
  if (first + count > d.rows)
    throw Error(what + ": rows " + std::to_string(first) + ".." + std::to_string(first + count) +
                " requested, the dataset has " + std::to_string(d.rows));
  RowSlab slab;
  if (count == 0) return slab;  // nothing to select (callers do no I/O)
  hsize_t start[2] = {first, 0}, n[2];
  const int rank = dims_of(count, d.cols, n);
  slab.file_space = own_space(H5Dget_space(ds));
  check(H5Sselect_hyperslab(slab.file_space.id(), H5S_SELECT_SET, start, nullptr, n, nullptr), what);
  slab.mem_space = own_space(H5Screate_simple(rank, n, nullptr));
  return slab;
}

}  // namespace

void read_from(hid_t ds, hid_t type, hsize_t first, hsize_t count, void* out,
               const std::string& name) {
  QuietErrors quiet;
  const std::string what = "read " + name;
  RowSlab slab = select_rows(ds, first, count, what);
  if (count == 0) return;
  check(H5Dread(ds, type, slab.mem_space.id(), slab.file_space.id(), transfer().id(), out), what);
}

void write_rows(hid_t loc, const std::string& name, hid_t type, hsize_t first, hsize_t count,
                const void* data) {
  QuietErrors quiet;
  const std::string what = "write " + name;
  Handle ds = open_dataset(loc, name);
  RowSlab slab = select_rows(ds.id(), first, count, what);
  if (count == 0) return;
  check(H5Dwrite(ds.id(), type, slab.mem_space.id(), slab.file_space.id(), transfer().id(), data),
        what);
}

void create(hid_t loc, const std::string& name, hid_t type, hsize_t rows, hsize_t cols,
            const void* data, const Storage& storage) {
  QuietErrors quiet;
  const std::string what = "create dataset " + name;
  hsize_t d[2], maxd[2] = {H5S_UNLIMITED, cols}, chunk[2] = {1, cols};
  const int rank = dims_of(rows, cols, d);
  const size_t row_bytes = H5Tget_size(type) * std::max<hsize_t>(cols, 1);
  const hsize_t cap = std::max<hsize_t>(1, (hsize_t{1} << 20) / std::max<size_t>(row_bytes, 1));
  chunk[0] = storage.chunk_rows > 0 ? storage.chunk_rows : std::clamp<hsize_t>(rows, 1, cap);
  Handle space = own_space(H5Screate_simple(rank, d, maxd));
  Handle dcpl = own_plist(H5Pcreate(H5P_DATASET_CREATE));
  check(H5Pset_chunk(dcpl.id(), rank, chunk), what);
  if (storage.deflate > 0) {
    check(H5Pset_shuffle(dcpl.id()), what);
    check(H5Pset_deflate(dcpl.id(), static_cast<unsigned>(std::min(storage.deflate, 9))), what);
  }
  Handle ds(check(H5Dcreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, dcpl.id(),
                             H5P_DEFAULT),
                  what),
            H5Dclose);
  if (rows > 0) check(H5Dwrite(ds.id(), type, H5S_ALL, H5S_ALL, transfer().id(), data), what);
}

void append(hid_t loc, const std::string& name, hid_t type, const void* data, hsize_t rows) {
  if (rows == 0) return;
  QuietErrors quiet;
  const std::string what = "append to " + name;
  Handle ds = open_dataset(loc, name);
  Dims old = dims_of_dataset(ds.id(), name);
  hsize_t d[2], start[2] = {old.rows, 0}, count[2];
  const int rank = dims_of(old.rows + rows, old.cols, d);
  dims_of(rows, old.cols, count);
  check(H5Dset_extent(ds.id(), d), what);
  Handle file_space = own_space(H5Dget_space(ds.id()));
  check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, count, nullptr), what);
  Handle mem_space = own_space(H5Screate_simple(rank, count, nullptr));
  check(H5Dwrite(ds.id(), type, mem_space.id(), file_space.id(), transfer().id(), data), what);
}

void resize(hid_t loc, const std::string& name, hsize_t rows) {
  QuietErrors quiet;
  Handle ds = open_dataset(loc, name);
  Dims old = dims_of_dataset(ds.id(), name);
  hsize_t d[2];
  dims_of(rows, old.cols, d);
  check(H5Dset_extent(ds.id(), d), "resize " + name);
}

Dims dims(hid_t loc, const std::string& name) {
  QuietErrors quiet;
  Handle ds = open_dataset(loc, name);
  return dims_of_dataset(ds.id(), name);
}

void read(hid_t loc, const std::string& name, hid_t type, hsize_t first, hsize_t count,
          void* out) {
  Handle ds = open_dataset(loc, name);
  read_from(ds.id(), type, first, count, out, name);
}

void create_bools(hid_t loc, const std::string& name, const std::vector<uint8_t>& data,
                  const Storage& storage) {
  Handle t = bool_type();
  create(loc, name, t.id(), data.size(), 0, data.data(), storage);
}

std::vector<uint8_t> read_bools(hid_t loc, const std::string& name, hsize_t first,
                                hsize_t count) {
  Handle t = bool_type();
  std::vector<uint8_t> out(count);
  read(loc, name, t.id(), first, count, out.data());
  return out;
}

void write_string(hid_t loc, const std::string& name, const std::string& text) {
  QuietErrors quiet;
  const std::string what = "write " + name;
  Handle t = string_type();
  Handle space = own_space(H5Screate(H5S_SCALAR));
  Handle ds(check(H5Dcreate2(loc, name.c_str(), t.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT),
                  what),
            H5Dclose);
  const char* p = text.c_str();
  check(H5Dwrite(ds.id(), t.id(), H5S_ALL, H5S_ALL, transfer().id(), &p), what);
}

std::string read_string(hid_t loc, const std::string& name) {
  QuietErrors quiet;
  const std::string what = "read " + name;
  Handle ds = open_dataset(loc, name);
  Handle t = string_type();
  Handle space = own_space(H5Dget_space(ds.id()));
  if (H5Sget_simple_extent_type(space.id()) != H5S_SCALAR)
    throw Error(what + ": expected a scalar string");
  char* p = nullptr;
  check(H5Dread(ds.id(), t.id(), H5S_ALL, H5S_ALL, transfer().id(), &p), what);
  std::string s = p ? p : "";
  H5Dvlen_reclaim(t.id(), space.id(), H5P_DEFAULT, &p);
  return s;
}

void write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& items) {
  QuietErrors quiet;
  const std::string what = "write " + name;
  Handle t = string_type();
  std::vector<const char*> ptrs;
  for (const std::string& s : items) ptrs.push_back(s.c_str());
  create(loc, name, t.id(), ptrs.size(), 0, ptrs.data(), Storage{});
}

std::vector<std::string> read_strings(hid_t loc, const std::string& name) {
  QuietErrors quiet;
  const std::string what = "read " + name;
  Handle ds = open_dataset(loc, name);
  Dims d = dims_of_dataset(ds.id(), name);
  Handle t = string_type();
  std::vector<char*> ptrs(d.rows, nullptr);
  if (d.rows > 0) check(H5Dread(ds.id(), t.id(), H5S_ALL, H5S_ALL, transfer().id(), ptrs.data()), what);
  std::vector<std::string> out;
  for (char* p : ptrs) out.emplace_back(p ? p : "");
  if (d.rows > 0) {
    Handle space = own_space(H5Dget_space(ds.id()));
    H5Dvlen_reclaim(t.id(), space.id(), H5P_DEFAULT, ptrs.data());
  }
  return out;
}

std::vector<std::string> read_strings_from(hid_t ds, hsize_t first, hsize_t count,
                                           const std::string& name) {
  if (dataset_dims(ds).cols != 0) throw Error("read " + name + ": expected a 1-D dataset of strings");
  Handle t = string_type();
  std::vector<char*> ptrs(count, nullptr);
  read_from(ds, t.id(), first, count, ptrs.data(), name);
  std::vector<std::string> out;
  for (char* p : ptrs) out.emplace_back(p ? p : "");
  if (count > 0) {
    QuietErrors quiet;
    Handle space = own_space(H5Screate_simple(1, &count, nullptr));
    H5Dvlen_reclaim(t.id(), space.id(), H5P_DEFAULT, ptrs.data());
  }
  return out;
}

// --- attributes -------------------------------------------------------------

void set_attr(hid_t obj, const std::string& name, int64_t value) {
  QuietErrors quiet;
  write_attr(obj, name, H5T_NATIVE_INT64, 0, true, &value);
}
void set_attr(hid_t obj, const std::string& name, uint64_t value) {
  QuietErrors quiet;
  write_attr(obj, name, H5T_NATIVE_UINT64, 0, true, &value);
}
void set_attr(hid_t obj, const std::string& name, double value) {
  QuietErrors quiet;
  write_attr(obj, name, H5T_NATIVE_DOUBLE, 0, true, &value);
}
void set_attr(hid_t obj, const std::string& name, const std::string& value) {
  QuietErrors quiet;
  Handle t = string_type();
  const char* p = value.c_str();
  write_attr(obj, name, t.id(), 0, true, &p);
}
void set_attr(hid_t obj, const std::string& name, const char* value) {
  set_attr(obj, name, std::string(value));
}
void set_attr(hid_t obj, const std::string& name, const std::vector<int64_t>& values) {
  QuietErrors quiet;
  write_attr(obj, name, H5T_NATIVE_INT64, values.size(), false, values.data());
}
void set_attr(hid_t obj, const std::string& name, const std::vector<double>& values) {
  QuietErrors quiet;
  write_attr(obj, name, H5T_NATIVE_DOUBLE, values.size(), false, values.data());
}
void set_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values) {
  QuietErrors quiet;
  Handle t = string_type();
  std::vector<const char*> ptrs;
  for (const std::string& s : values) ptrs.push_back(s.c_str());
  write_attr(obj, name, t.id(), ptrs.size(), false, ptrs.data());
}
void set_bool_attr(hid_t obj, const std::string& name, bool value) {
  QuietErrors quiet;
  Handle t = bool_type();
  int8_t v = value ? 1 : 0;
  write_attr(obj, name, t.id(), 0, true, &v);
}

bool has_attr(hid_t obj, const std::string& name) {
  QuietErrors quiet;
  return H5Aexists(obj, name.c_str()) > 0;
}

int64_t attr_int(hid_t obj, const std::string& name) {
  return read_scalar_attr<int64_t>(obj, name, H5T_NATIVE_INT64);
}
uint64_t attr_uint(hid_t obj, const std::string& name) {
  return read_scalar_attr<uint64_t>(obj, name, H5T_NATIVE_UINT64);
}
double attr_double(hid_t obj, const std::string& name) {
  return read_scalar_attr<double>(obj, name, H5T_NATIVE_DOUBLE);
}

std::string attr_string(hid_t obj, const std::string& name) {
  QuietErrors quiet;
  const std::string what = "attribute " + name;
  Handle a = open_attr(obj, name);
  Handle stored(check(H5Aget_type(a.id()), what), H5Tclose);
  if (H5Tget_class(stored.id()) != H5T_STRING) throw Error(what + ": not a string");
  if (H5Tis_variable_str(stored.id()) > 0) {
    Handle t = string_type();
    char* p = nullptr;
    check(H5Aread(a.id(), t.id(), &p), what);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  // A fixed-length string (as other writers may store it).
  std::string s(H5Tget_size(stored.id()), '\0');
  check(H5Aread(a.id(), stored.id(), s.data()), what);
  s.resize(std::strlen(s.c_str()));
  return s;
}

bool attr_bool(hid_t obj, const std::string& name) {
  QuietErrors quiet;
  const std::string what = "attribute " + name;
  Handle a = open_attr(obj, name);
  Handle stored(check(H5Aget_type(a.id()), what), H5Tclose);
  if (H5Tget_class(stored.id()) == H5T_ENUM) {
    Handle t = bool_type();
    int8_t v = 0;
    check(H5Aread(a.id(), t.id(), &v), what);
    return v != 0;
  }
  int64_t v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_INT64, &v), what);
  return v != 0;
}

}  // namespace runfile::h5

// runfile/table.cpp: the untyped half of table.h: buffers,
// HDF5 types, and writing, appending and reading columns.
#include "runfile/table.h"

#include <hdf5.h>

#include "sbb/environment.h"

namespace runfile {

hsize_t Shape::cols(Width w) const {
  switch (w) {
    case Width::one: return 0;
    case Width::point: return sbb::kMaxPointDim;
    case Width::state: return static_cast<hsize_t>(state);
    case Width::raw: return static_cast<hsize_t>(raw);
    case Width::path: return static_cast<hsize_t>(path);
    case Width::code: return 4;
  }
  return 0;
}

namespace detail {

Buffer empty_buffer(Type type) {
  switch (type) {
    case Type::boolean:
    case Type::uint8: return std::vector<uint8_t>{};
    case Type::enumeration: return std::vector<int8_t>{};
    case Type::int32: return std::vector<int32_t>{};
    case Type::int64: return std::vector<int64_t>{};
    case Type::uint64: return std::vector<uint64_t>{};
    case Type::float64: return std::vector<double>{};
    case Type::text: return std::vector<std::string>{};
  }
  return std::vector<double>{};
}

namespace {
// What HDF5 writes from: the buffer's numbers, or for text the C strings of
// its elements (kept in `ptrs`, which must outlive the write).
const void* write_data(const Buffer& b, std::vector<const char*>& ptrs) {
  if (const auto* text = std::get_if<std::vector<std::string>>(&b)) {
    ptrs.clear();
    for (const std::string& s : *text) ptrs.push_back(s.c_str());
    return ptrs.data();
  }
  return std::visit([](const auto& v) { return static_cast<const void*>(v.data()); }, b);
}
// Where HDF5 reads numbers into (text is read by h5::read_strings_from).
void* read_data(Buffer& b) {
  return std::visit(
      [](auto& v) -> void* {
        using V = std::remove_cvref_t<decltype(v)>;
        if constexpr (std::is_same_v<V, std::vector<std::string>>)
          throw std::logic_error("text is not read into a number buffer");
        else
          return v.data();
      },
      b);
}
void resize_buffer(Buffer& b, size_t n) {
  std::visit([n](auto& v) { v.resize(n); }, b);
}
}  // namespace

h5::Handle hdf5_type(Type type, const std::vector<std::string>& enum_names) {
  switch (type) {
    case Type::boolean: return h5::bool_type();
    case Type::enumeration: return h5::enum_type(enum_names);
    case Type::uint8: return h5::Handle(H5Tcopy(H5T_NATIVE_UINT8), H5Tclose);
    case Type::int32: return h5::Handle(H5Tcopy(H5T_NATIVE_INT32), H5Tclose);
    case Type::int64: return h5::Handle(H5Tcopy(H5T_NATIVE_INT64), H5Tclose);
    case Type::uint64: return h5::Handle(H5Tcopy(H5T_NATIVE_UINT64), H5Tclose);
    case Type::float64: return h5::Handle(H5Tcopy(H5T_NATIVE_DOUBLE), H5Tclose);
    case Type::text: return h5::string_type();
  }
  throw std::logic_error("unknown column type");
}

std::string describe(Type type, Width width, const std::vector<std::string>& enum_names) {
  std::string t;
  switch (type) {
    case Type::boolean: t = "bool"; break;
    case Type::enumeration:
      t = "enum int8:";
      for (size_t i = 0; i < enum_names.size(); ++i)
        t += (i ? ", " : " ") + enum_names[i] + " = " + std::to_string(i);
      break;
    case Type::uint8: t = "uint8"; break;
    case Type::int32: t = "int32"; break;
    case Type::int64: t = "int64"; break;
    case Type::uint64: t = "uint64"; break;
    case Type::float64: t = "float64"; break;
    case Type::text: t = "string"; break;
  }
  switch (width) {
    case Width::one: break;
    case Width::point: t += " (N x 8)"; break;
    case Width::state: t += " (N x state_dim)"; break;
    case Width::raw: t += " (N x raw_dim)"; break;
    case Width::path: t += " (N x path_levels)"; break;
    case Width::code: t += " (N x 4)"; break;
  }
  return t;
}

void write_columns(hid_t loc, const std::vector<ColumnInfo>& cols, const Shape& shape,
                   const std::vector<Buffer>& buffers, hsize_t rows, const h5::Storage& storage) {
  std::vector<const char*> ptrs;
  for (size_t k = 0; k < cols.size(); ++k) {
    if (cols[k].type == Type::text && cols[k].width != Width::one)
      throw std::logic_error(*cols[k].name + ": a text column is 1-D");
    h5::Handle t = hdf5_type(cols[k].type, *cols[k].enum_names);
    h5::create(loc, *cols[k].name, t.id(), rows, shape.cols(cols[k].width),
               write_data(buffers[k], ptrs), storage);
  }
}

void append_columns(hid_t loc, const std::vector<ColumnInfo>& cols, const std::vector<Buffer>& buffers,
                    hsize_t rows) {
  std::vector<const char*> ptrs;
  for (size_t k = 0; k < cols.size(); ++k) {
    if (cols[k].optional && !h5::exists(loc, *cols[k].name)) continue;
    h5::Handle t = hdf5_type(cols[k].type, *cols[k].enum_names);
    h5::append(loc, *cols[k].name, t.id(), write_data(buffers[k], ptrs), rows);
  }
}

void open_columns(hid_t loc, const std::vector<ColumnInfo>& cols, std::vector<h5::Handle>& datasets,
                  std::vector<size_t>& widths) {
  datasets.clear();
  widths.assign(cols.size(), 1);
  for (size_t k = 0; k < cols.size(); ++k) {
    if (cols[k].optional && !h5::exists(loc, *cols[k].name)) {
      datasets.emplace_back();
      continue;
    }
    datasets.push_back(h5::open_dataset(loc, *cols[k].name));
    const h5::Dims d = h5::dataset_dims(datasets.back().id());
    widths[k] = d.cols == 0 ? 1 : static_cast<size_t>(d.cols);
  }
}

void read_columns(const std::vector<ColumnInfo>& cols, const std::vector<h5::Handle>& datasets,
                  const std::vector<size_t>& widths, hsize_t first, hsize_t count,
                  std::vector<Buffer>& buffers) {
  buffers.clear();
  for (size_t k = 0; k < cols.size(); ++k) {
    buffers.push_back(empty_buffer(cols[k].type));
    if (datasets[k].id() < 0) continue;
    if (cols[k].type == Type::text) {
      buffers[k] = h5::read_strings_from(datasets[k].id(), first, count, *cols[k].name);
      continue;
    }
    resize_buffer(buffers[k], static_cast<size_t>(count) * widths[k]);
    h5::Handle t = hdf5_type(cols[k].type, *cols[k].enum_names);
    h5::read_from(datasets[k].id(), t.id(), first, count, read_data(buffers[k]), *cols[k].name);
  }
}

}  // namespace detail
}  // namespace runfile

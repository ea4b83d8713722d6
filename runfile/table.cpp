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
  }
  return std::vector<double>{};
}

namespace {
const void* buffer_data(const Buffer& b) {
  return std::visit([](const auto& v) { return static_cast<const void*>(v.data()); }, b);
}
void* buffer_data(Buffer& b) {
  return std::visit([](auto& v) { return static_cast<void*>(v.data()); }, b);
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
  for (size_t k = 0; k < cols.size(); ++k) {
    h5::Handle t = hdf5_type(cols[k].type, *cols[k].enum_names);
    h5::create(loc, *cols[k].name, t.id(), rows, shape.cols(cols[k].width), buffer_data(buffers[k]),
               storage);
  }
}

void append_columns(hid_t loc, const std::vector<ColumnInfo>& cols, const std::vector<Buffer>& buffers,
                    hsize_t rows) {
  for (size_t k = 0; k < cols.size(); ++k) {
    if (cols[k].optional && !h5::exists(loc, *cols[k].name)) continue;
    h5::Handle t = hdf5_type(cols[k].type, *cols[k].enum_names);
    h5::append(loc, *cols[k].name, t.id(), buffer_data(buffers[k]), rows);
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
    resize_buffer(buffers[k], static_cast<size_t>(count) * widths[k]);
    h5::Handle t = hdf5_type(cols[k].type, *cols[k].enum_names);
    h5::read_from(datasets[k].id(), t.id(), first, count, buffer_data(buffers[k]), *cols[k].name);
  }
}

}  // namespace detail
}  // namespace runfile

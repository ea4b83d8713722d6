// runfile/table.h: tables of records, each declared once as a
// list of columns (name, stored type, width, unit, meaning, and how to get
// the value from a C++ record and put it back). One declaration drives
// creating a table, appending rows, reading them back, cutting it back, the
// names the layout check requires, and the tables of docs/hdf5-layout.md
// (records.h declares every record; tests compare the docs with it).
//
// A table is columns of one HDF5 group: one dataset per column, all of the
// same length, row i of each is record i (docs/hdf5-layout.md,
// "Conventions"). Several tables may share a group (a level's hosts and
// their outcomes) when their column names differ.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "runfile/h5.h"

namespace runfile {

// How a column's elements are stored.
enum class Type : int8_t {
  boolean,      // the int8 enum {FALSE, TRUE} h5py reads as numpy bool; memory uint8_t
  enumeration,  // an int8 enum with named members; memory int8_t
  uint8,
  int32,
  int64,
  uint64,
  float64,
  text,         // a variable-length UTF-8 string (h5::write_strings' type); memory std::string
};

// Elements per row: 1 (a 1-D dataset), or a fixed vector whose size the
// file's task fixes (numbers only: a text column is 1-D).
enum class Width : int8_t { one, point, state, raw, path, code };

// The sizes the widths take in one file.
struct Shape {
  int state = 0;  // observation size
  int raw = 0;    // raw state size
  int path = 0;   // decision path levels
  // Columns of a dataset of width `w` (0: 1-D).
  h5::Size cols(Width w) const;
};

// One column's values for many rows, row-major, in its memory type.
using Buffer = std::variant<std::vector<uint8_t>, std::vector<int8_t>, std::vector<int32_t>,
                            std::vector<int64_t>, std::vector<uint64_t>, std::vector<double>,
                            std::vector<std::string>>;

// One column of a table of records R.
template <class R>
struct Column {
  std::string name;
  Type type = Type::float64;
  Width width = Width::one;
  std::string unit;                     // "" if none
  std::string meaning;                  // one line, for docs/hdf5-layout.md
  std::vector<std::string> enum_names;  // Type::enumeration: member i is value i
  // Appends record r's value(s) (cols of them when the width is not one).
  std::function<void(const R& r, Buffer& out, size_t cols)> put;
  // Sets record r's field from row `row` of `in`.
  std::function<void(R& r, const Buffer& in, size_t row, size_t cols)> get;
  // A file may lack this column (readers then leave the field as R's
  // default and fill it otherwise).
  bool optional = false;
};

template <class R>
using Columns = std::vector<Column<R>>;

// --- declaring columns --------------------------------------------------------

namespace detail {

template <class T> struct Elem { using type = T; };
template <class T, size_t N> struct Elem<std::array<T, N>> { using type = T; };
template <class T> struct Elem<std::vector<T>> { using type = T; };
template <class T> inline constexpr bool kIsArray = false;
template <class T, size_t N> inline constexpr bool kIsArray<std::array<T, N>> = true;
template <class T> inline constexpr bool kIsVector = false;
template <class T> inline constexpr bool kIsVector<std::vector<T>> = true;

// The stored type and memory type of a C++ element type.
template <class E>
constexpr Type type_of() {
  if constexpr (std::is_same_v<E, bool>) return Type::boolean;
  else if constexpr (std::is_enum_v<E>) return Type::enumeration;
  else if constexpr (std::is_same_v<E, uint8_t>) return Type::uint8;
  else if constexpr (std::is_same_v<E, int32_t>) return Type::int32;
  else if constexpr (std::is_same_v<E, int64_t>) return Type::int64;
  else if constexpr (std::is_same_v<E, uint64_t>) return Type::uint64;
  else if constexpr (std::is_same_v<E, std::string>) return Type::text;
  else {
    static_assert(std::is_same_v<E, double>, "columns hold bool, enums, integers, double or text");
    return Type::float64;
  }
}
template <class E>
using Memory = std::conditional_t<
    std::is_same_v<E, bool>, uint8_t,
    std::conditional_t<std::is_enum_v<E>, int8_t, E>>;

}  // namespace detail

// A column holding a field of the record: `ref` is the member, or, for a
// field further in, a function returning a reference to it, e.g.
//   field<GenerationStats>("raw_max", &GenerationStats::raw_max, "G", "best host's mean G");
//   field<EpisodeRow>("seed", [](auto& r) -> auto& { return r.info.seed; }, "-", "...");
// The field may be bool, an int8 enum, an integer, double, or a std::array
// or std::vector of those (then `width` says how many a row holds), or a
// std::string (one per row).
template <class R, class Ref>
Column<R> field(std::string name, Ref ref, std::string unit, std::string meaning,
                Width width = Width::one, std::vector<std::string> enum_names = {}) {
  using F = std::remove_cvref_t<decltype(std::invoke(ref, std::declval<R&>()))>;
  using E = typename detail::Elem<F>::type;
  using M = detail::Memory<E>;
  Column<R> c{std::move(name), detail::type_of<E>(), width, std::move(unit), std::move(meaning),
              std::move(enum_names), {}, {}};
  c.put = [ref](const R& r, Buffer& out, size_t cols) {
    auto& v = std::get<std::vector<M>>(out);
    const F& f = std::invoke(ref, const_cast<R&>(r));
    if constexpr (detail::kIsArray<F> || detail::kIsVector<F>) {
      if (f.size() < cols) throw std::logic_error("a record's vector is narrower than its column");
      for (size_t k = 0; k < cols; ++k) v.push_back(static_cast<M>(f[k]));
    } else {
      v.push_back(static_cast<M>(f));
    }
  };
  c.get = [ref](R& r, const Buffer& in, size_t row, size_t cols) {
    const auto& v = std::get<std::vector<M>>(in);
    F& f = std::invoke(ref, r);
    if constexpr (detail::kIsArray<F> || detail::kIsVector<F>) {
      if constexpr (detail::kIsVector<F>) f.resize(cols);
      for (size_t k = 0; k < cols && k < f.size(); ++k) f[k] = static_cast<E>(v[row * cols + k]);
    } else {
      if constexpr (std::is_same_v<E, bool>) f = v[row] != 0;
      else f = static_cast<E>(v[row]);
    }
  };
  return c;
}

// A scalar column computed from the record (`get`) and given back to it
// (`set`, which may use it to size a variable-length part), e.g. a count.
template <class R, class T>
Column<R> computed(std::string name, T (*get)(const R&), void (*set)(R&, T), std::string unit,
                   std::string meaning) {
  using M = detail::Memory<T>;
  Column<R> c{std::move(name), detail::type_of<T>(), Width::one, std::move(unit),
              std::move(meaning), {}, {}, {}};
  c.put = [get](const R& r, Buffer& out, size_t) { std::get<std::vector<M>>(out).push_back(static_cast<M>(get(r))); };
  c.get = [set](R& r, const Buffer& in, size_t row, size_t) {
    set(r, static_cast<T>(std::get<std::vector<M>>(in)[row]));
  };
  return c;
}

// The columns of record S, for records R that hold an S at `ref` (a member,
// or a function returning a reference to it), their names prefixed with
// `prefix` (the outcome of an episode, of a host's point).
template <class R, class S, class Ref>
Columns<R> embed(const std::string& prefix, Ref ref, const Columns<S>& inner) {
  Columns<R> out;
  for (const Column<S>& s : inner) {
    Column<R> c{prefix + s.name, s.type, s.width, s.unit, s.meaning, s.enum_names, {}, {}, s.optional};
    c.put = [ref, put = s.put](const R& r, Buffer& b, size_t cols) {
      put(std::invoke(ref, const_cast<R&>(r)), b, cols);
    };
    c.get = [ref, get = s.get](R& r, const Buffer& b, size_t row, size_t cols) {
      get(std::invoke(ref, r), b, row, cols);
    };
    out.push_back(std::move(c));
  }
  return out;
}

// Concatenates column lists.
template <class R>
Columns<R> operator+(Columns<R> a, const Columns<R>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// --- the untyped core (table.cpp) ---------------------------------------------

namespace detail {

// An empty buffer of the column type's memory type.
Buffer empty_buffer(Type type);
// The HDF5 type of a column (memory and file type are the same).
h5::Handle hdf5_type(Type type, const std::vector<std::string>& enum_names);
// What a column is, as docs/hdf5-layout.md writes it ("int64", "bool",
// "float64 (N x state_dim)", "enum int8: TRAINING = 0, ...").
std::string describe(Type type, Width width, const std::vector<std::string>& enum_names);

struct ColumnInfo {
  const std::string* name;
  Type type;
  Width width;
  const std::vector<std::string>* enum_names;
  bool optional;
};
// Creates one dataset per column in `loc`, filled from `buffers` (rows of them).
void write_columns(h5::Id loc, const std::vector<ColumnInfo>& cols, const Shape& shape,
                   const std::vector<Buffer>& buffers, h5::Size rows, const h5::Storage& storage);
// Appends `rows` rows from `buffers` to the existing datasets.
void append_columns(h5::Id loc, const std::vector<ColumnInfo>& cols, const std::vector<Buffer>& buffers,
                    h5::Size rows);
// The datasets of `cols` in `loc`, opened (an invalid handle for absent
// optional columns; h5::Error for other absent ones), and their widths (1 for 1-D).
void open_columns(h5::Id loc, const std::vector<ColumnInfo>& cols, std::vector<h5::Handle>& datasets,
                  std::vector<size_t>& widths);
// Reads rows [first, first + count) of each open dataset into `buffers`.
void read_columns(const std::vector<ColumnInfo>& cols, const std::vector<h5::Handle>& datasets,
                  const std::vector<size_t>& widths, h5::Size first, h5::Size count,
                  std::vector<Buffer>& buffers);

template <class R>
std::vector<ColumnInfo> infos(const Columns<R>& cols) {
  std::vector<ColumnInfo> out;
  for (const Column<R>& c : cols) out.push_back({&c.name, c.type, c.width, &c.enum_names, c.optional});
  return out;
}

template <class R>
std::vector<Buffer> gather(const Columns<R>& cols, const Shape& shape, const std::vector<R>& rows) {
  std::vector<Buffer> bufs;
  for (const Column<R>& c : cols) bufs.push_back(empty_buffer(c.type));
  for (const R& r : rows)
    for (size_t k = 0; k < cols.size(); ++k) {
      const h5::Size w = shape.cols(cols[k].width);
      cols[k].put(r, bufs[k], w == 0 ? 1 : static_cast<size_t>(w));
    }
  return bufs;
}

}  // namespace detail

// --- tables -------------------------------------------------------------------

// Writes `rows` as new datasets in `loc` (a table written once).
template <class R>
void write_table(h5::Id loc, const Columns<R>& cols, const Shape& shape, const std::vector<R>& rows,
                 const h5::Storage& storage) {
  detail::write_columns(loc, detail::infos(cols), shape, detail::gather(cols, shape, rows),
                        rows.size(), storage);
}

// Creates the empty datasets of a table that grows (append_table).
template <class R>
void create_table(h5::Id loc, const Columns<R>& cols, const Shape& shape, const h5::Storage& storage) {
  write_table(loc, cols, shape, std::vector<R>{}, storage);
}

// Appends `rows` to the table in `loc`.
template <class R>
void append_table(h5::Id loc, const Columns<R>& cols, const Shape& shape, const std::vector<R>& rows) {
  if (rows.empty()) return;
  detail::append_columns(loc, detail::infos(cols), detail::gather(cols, shape, rows), rows.size());
}

// A table opened for many reads: its datasets stay open, so their chunk
// caches stay warm between reads (one episode at a time from a long log).
// Optional columns absent from the file are left as R's defaults.
template <class R>
class TableReader {
 public:
  // The table in `loc`, which must outlive the reader; `cols` too.
  TableReader(h5::Id loc, const Columns<R>& cols) : cols_(&cols) {
    detail::open_columns(loc, detail::infos(cols), datasets_, widths_);
    bool first = true;
    for (const h5::Handle& d : datasets_) {
      if (d.id() < 0) continue;
      const h5::Size n = h5::dataset_dims(d.id()).rows;
      if (first) rows_ = n;
      else if (n != rows_) lengths_agree_ = false;
      first = false;
    }
  }
  // The length of its first stored column.
  h5::Size rows() const { return rows_; }
  // True if every stored column is that long (false: a damaged table).
  bool lengths_agree() const { return lengths_agree_; }
  // True if column k is stored.
  bool has(size_t k) const { return datasets_[k].id() >= 0; }
  // Rows [first, first + count); h5::Error if they are not all there.
  std::vector<R> read(h5::Size first, h5::Size count) const {
    std::vector<Buffer> bufs;
    detail::read_columns(detail::infos(*cols_), datasets_, widths_, first, count, bufs);
    std::vector<R> out(count);
    for (size_t k = 0; k < cols_->size(); ++k) {
      if (!has(k)) continue;
      for (h5::Size i = 0; i < count; ++i) (*cols_)[k].get(out[i], bufs[k], i, widths_[k]);
    }
    return out;
  }

 private:
  const Columns<R>* cols_;
  std::vector<h5::Handle> datasets_;
  std::vector<size_t> widths_;
  h5::Size rows_ = 0;
  bool lengths_agree_ = true;
};

// Every row of the table in `loc`.
template <class R>
std::vector<R> read_table(h5::Id loc, const Columns<R>& cols) {
  TableReader<R> reader(loc, cols);
  return reader.read(0, reader.rows());
}

// Rows of the table in `loc` (the length of its first required column).
template <class R>
h5::Size table_rows(h5::Id loc, const Columns<R>& cols) {
  for (const Column<R>& c : cols)
    if (!c.optional) return h5::dims(loc, c.name).rows;
  throw std::logic_error("a table without a required column");
}

// Replaces the table in `loc` by `rows`: its columns' datasets are removed
// and written anew, in declaration order (a table written once that changes
// as a whole, the schedule that `sbb run --extend` lengthens).
template <class R>
void replace_table(h5::Id loc, const Columns<R>& cols, const Shape& shape, const std::vector<R>& rows,
                   const h5::Storage& storage) {
  for (const Column<R>& c : cols)
    if (h5::exists(loc, c.name)) h5::unlink(loc, c.name);
  write_table(loc, cols, shape, rows, storage);
}

// Cuts every column of the table in `loc` back to `rows` rows (absent
// columns are skipped).
template <class R>
void truncate_table(h5::Id loc, const Columns<R>& cols, h5::Size rows) {
  for (const Column<R>& c : cols)
    if (h5::exists(loc, c.name)) h5::resize(loc, c.name, rows);
}

// The columns' names.
template <class R>
std::vector<std::string> column_names(const Columns<R>& cols) {
  std::vector<std::string> out;
  for (const Column<R>& c : cols) out.push_back(c.name);
  return out;
}

// The table as docs/hdf5-layout.md shows it: "| column | type | unit |
// meaning |" and one row per column.
template <class R>
std::string markdown(const Columns<R>& cols) {
  std::string out = "| column | type | unit | meaning |\n|---|---|---|---|\n";
  for (const Column<R>& c : cols)
    out += "| `" + c.name + "` | " + detail::describe(c.type, c.width, c.enum_names) + " | " +
           c.unit + " | " + c.meaning + " |\n";
  return out;
}

}  // namespace runfile

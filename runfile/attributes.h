// runfile/attributes.h: a record stored as the attributes of one HDF5
// object, declared once as a list of attributes like a table's columns
// (table.h): the checkpoint's scalars, /task's shapes (records.h). Writing
// and reading both come from the list, so a field is one line there.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "runfile/h5.h"

namespace runfile {

// One attribute of a record R.
template <class R>
struct Attribute {
  std::string name;
  std::string meaning;  // one line
  std::function<void(h5::Id obj, const R& r)> write;
  std::function<void(h5::Id obj, R& r)> read;
};

template <class R>
using Attributes = std::vector<Attribute<R>>;

namespace detail {

// Stores `v` as HDF5 attribute `name` of `obj`: bool as h5py's bool, signed
// integers (and enums) as int64, unsigned ones as uint64, double, string.
template <class F>
void put_attribute(h5::Id obj, const std::string& name, const F& v) {
  if constexpr (std::is_same_v<F, bool>) h5::set_bool_attr(obj, name, v);
  else if constexpr (std::is_enum_v<F> || (std::is_integral_v<F> && std::is_signed_v<F>))
    h5::set_attr(obj, name, static_cast<int64_t>(v));
  else if constexpr (std::is_integral_v<F>) h5::set_attr(obj, name, static_cast<uint64_t>(v));
  else if constexpr (std::is_same_v<F, double>) h5::set_attr(obj, name, v);
  else {
    static_assert(std::is_same_v<F, std::string>, "attributes hold bool, integers, double or text");
    h5::set_attr(obj, name, v);
  }
}

template <class F>
F get_attribute(h5::Id obj, const std::string& name) {
  if constexpr (std::is_same_v<F, bool>) return h5::attr_bool(obj, name);
  else if constexpr (std::is_enum_v<F> || (std::is_integral_v<F> && std::is_signed_v<F>))
    return static_cast<F>(h5::attr_int(obj, name));
  else if constexpr (std::is_integral_v<F>) return static_cast<F>(h5::attr_uint(obj, name));
  else if constexpr (std::is_same_v<F, double>) return h5::attr_double(obj, name);
  else return h5::attr_string(obj, name);
}

}  // namespace detail

// An attribute holding a field of the record: `ref` is the member, or a
// function returning a reference to a field further in, as table.h's field.
template <class R, class Ref>
Attribute<R> attribute(std::string name, Ref ref, std::string meaning) {
  using F = std::remove_cvref_t<decltype(std::invoke(ref, std::declval<R&>()))>;
  Attribute<R> a{name, std::move(meaning), {}, {}};
  a.write = [ref, name](h5::Id obj, const R& r) {
    detail::put_attribute<F>(obj, name, std::invoke(ref, const_cast<R&>(r)));
  };
  a.read = [ref, name](h5::Id obj, R& r) {
    std::invoke(ref, r) = detail::get_attribute<F>(obj, name);
  };
  return a;
}

// An attribute computed from the record (`get`) and given back to it
// (`set`): a value the record keeps behind accessors (a generator's state).
template <class R, class T>
Attribute<R> computed_attribute(std::string name, T (*get)(const R&), void (*set)(R&, T),
                                std::string meaning) {
  Attribute<R> a{name, std::move(meaning), {}, {}};
  a.write = [get, name](h5::Id obj, const R& r) { detail::put_attribute<T>(obj, name, get(r)); };
  a.read = [set, name](h5::Id obj, R& r) { set(r, detail::get_attribute<T>(obj, name)); };
  return a;
}

// Writes (replacing) every attribute of `r` on `obj`, in declaration order.
template <class R>
void write_attributes(h5::Id obj, const Attributes<R>& attrs, const R& r) {
  for (const Attribute<R>& a : attrs) a.write(obj, r);
}

// Reads every attribute of `attrs` from `obj` into `r` (h5::Error if one is absent).
template <class R>
void read_attributes(h5::Id obj, const Attributes<R>& attrs, R& r) {
  for (const Attribute<R>& a : attrs) a.read(obj, r);
}

}  // namespace runfile

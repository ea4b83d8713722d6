// base/config.cpp: Config and ConfigTable over toml++.
#include "base/config.h"

#include "base/format.h"

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace sbb {

struct Config::Impl {
  toml::table doc;
  // Keys read by a getter, per table.
  std::map<const toml::table*, std::set<std::string>> read;
  // Keys set from the command line, per table: the option that set them,
  // for errors. Tables that --set created are listed in their parent.
  std::map<std::pair<const toml::table*, std::string>, std::string> overridden;
};

namespace {

toml::table* as_table(void* t) { return static_cast<toml::table*>(t); }

// What a value is, for "expected ..., got X" messages: the value itself for
// numbers and booleans ("got 2.5"), quoted for strings, the kind otherwise.
std::string describe_value(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "\"" + std::string(n.as_string()->get()) + "\"";
    case toml::node_type::integer: return std::to_string(n.as_integer()->get());
    case toml::node_type::floating_point: return format_number(n.as_floating_point()->get());
    case toml::node_type::boolean: return n.as_boolean()->get() ? "true" : "false";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

// "[lo, hi]" or "(lo, hi]".
std::string interval(double lo, double hi, bool open_lo) {
  return (open_lo ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + "]";
}

std::string interval(int64_t lo, int64_t hi) {
  return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

}  // namespace

// --- ConfigTable ----------------------------------------------------------

void ConfigTable::mark(const std::string& key) const {
  owner_->impl_->read[as_table(table_)].insert(key);
}

bool ConfigTable::has(const std::string& key) const {
  return as_table(table_)->contains(key);
}

bool ConfigTable::has_known(const std::string& key) {
  mark(key);
  return has(key);
}

std::string ConfigTable::qualified(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

int ConfigTable::line(const std::string& key) const {
  const toml::table* t = as_table(table_);
  const toml::node* n = key.empty() ? nullptr : t->get(key);
  return static_cast<int>((n ? n->source() : t->source()).begin.line);
}

void ConfigTable::fail_at(int line, int column, const std::string& message) const {
  std::string where = owner_->name_.empty() ? std::string("<config>") : owner_->name_;
  if (line > 0) {
    where += ":" + std::to_string(line);
    if (owner_->positions_ == Positions::line_and_column) where += ":" + std::to_string(column);
  }
  throw ConfigError(where + ": " + message);
}

void ConfigTable::fail(const std::string& key, const std::string& message) const {
  const toml::table* t = as_table(table_);
  auto o = owner_->impl_->overridden.find({t, key});
  if (o != owner_->impl_->overridden.end()) {
    // A key the command line set: name the option. A table it created
    // (--set foo.bar=1 making [foo]) is named too, as the option's subject
    // may differ from the key.
    const bool leaf = !t->get(key) || !t->get(key)->is_table();
    throw ConfigError(o->second + ": " + (leaf ? message : qualified(key) + ": " + message));
  }
  const toml::node* n = t->get(key);
  const toml::source_region& src = n ? n->source() : t->source();
  fail_at(static_cast<int>(src.begin.line), static_cast<int>(src.begin.column),
          qualified(key) + ": " + message);
}

void ConfigTable::fail_table(const std::string& message) const {
  const toml::source_region& src = as_table(table_)->source();
  fail_at(static_cast<int>(src.begin.line), static_cast<int>(src.begin.column), message);
}

void ConfigTable::set_integer(const std::string& key, int64_t value) {
  as_table(table_)->insert_or_assign(key, value);
}

bool ConfigTable::overridden(const std::string& key) const {
  return owner_->impl_->overridden.count({as_table(table_), key}) > 0;
}

void ConfigTable::erase(const std::string& key) { as_table(table_)->erase(key); }

void ConfigTable::set_string(const std::string& key, const std::string& value) {
  as_table(table_)->insert_or_assign(key, value);
}

namespace {

// The finite number `n` holds (integers accepted); `fail` reports a
// wrong type or a non-finite value.
template <class Fail>
double number_of(const toml::node& n, Fail fail) {
  double v = 0;
  if (auto i = n.as_integer()) v = static_cast<double>(i->get());
  else if (auto f = n.as_floating_point()) v = f->get();
  else fail("expected a number, got " + describe_value(n));
  if (!std::isfinite(v)) fail("expected a finite number, got " + describe_value(n));
  return v;
}

}  // namespace

double ConfigTable::number(const std::string& key, double def, double lo, double hi,
                           bool open_lo) {
  toml::table* t = as_table(table_);
  if (!t->get(key)) {
    mark(key);
    t->insert(key, def);
    return def;
  }
  return required_number(key, lo, hi, open_lo);
}

double ConfigTable::required_number(const std::string& key, double lo, double hi, bool open_lo) {
  mark(key);
  const toml::node* n = as_table(table_)->get(key);
  if (!n)
    fail_table("missing key " + qualified(key) + " (expected a number in " +
               interval(lo, hi, open_lo) + ")");
  double v = number_of(*n, [&](const std::string& m) { fail(key, m); });
  if (!(open_lo ? v > lo : v >= lo) || !(v <= hi))
    fail(key, "expected a number in " + interval(lo, hi, open_lo) + ", got " + format_number(v));
  return v;
}

int64_t ConfigTable::integer(const std::string& key, int64_t def, int64_t lo, int64_t hi) {
  toml::table* t = as_table(table_);
  if (!t->get(key)) {
    mark(key);
    t->insert(key, def);
    return def;
  }
  return required_integer(key, lo, hi);
}

int64_t ConfigTable::required_integer(const std::string& key, int64_t lo, int64_t hi) {
  mark(key);
  const toml::node* n = as_table(table_)->get(key);
  if (!n) fail_table("missing key " + qualified(key) + " (expected an integer in " + interval(lo, hi) + ")");
  auto i = n->as_integer();
  if (!i) fail(key, "expected an integer, got " + describe_value(*n));
  int64_t v = i->get();
  if (v < lo || v > hi)
    fail(key, "expected an integer in " + interval(lo, hi) + ", got " + std::to_string(v));
  return v;
}

bool ConfigTable::boolean(const std::string& key, bool def) {
  mark(key);
  toml::table* t = as_table(table_);
  const toml::node* n = t->get(key);
  if (!n) {
    t->insert(key, def);
    return def;
  }
  auto b = n->as_boolean();
  if (!b) fail(key, "expected true or false, got " + describe_value(*n));
  return b->get();
}

std::string ConfigTable::string(const std::string& key, const std::string& def) {
  mark(key);
  toml::table* t = as_table(table_);
  const toml::node* n = t->get(key);
  if (!n) {
    t->insert(key, def);
    return def;
  }
  auto s = n->as_string();
  if (!s) fail(key, "expected a string, got " + describe_value(*n));
  return s->get();
}

std::string ConfigTable::choice(const std::string& key, const std::string& def,
                                const std::vector<std::string>& choices) {
  std::string v = string(key, def);
  for (const auto& c : choices)
    if (c == v) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  fail(key, "expected one of " + list + ", got \"" + v + "\"");
}

std::string ConfigTable::existing_file(const std::string& key, const std::string& what,
                                       const std::string& example) {
  namespace fs = std::filesystem;
  if (!has(key)) fail(key, "expected " + what + ", e.g. " + key + " = \"" + example + "\"");
  const std::string given = string(key, "");
  const std::string path = owner_->resolve_path(given);
  if (fs::is_regular_file(path)) return path;
  std::string tried;
  if (!fs::path(given).is_absolute() && !owner_->source_.empty())
    tried = fs::absolute(fs::path(owner_->source_).parent_path() / given).lexically_normal().string() +
            " (beside " + owner_->source_ + "), ";
  tried += fs::absolute(given).lexically_normal().string() +
           (fs::path(given).is_absolute() ? "" : " (from the working directory)");
  fail(key, "cannot find " + what + " \"" + given + "\": tried " + tried);
}

std::vector<double> ConfigTable::numbers(const std::string& key, const std::vector<double>& def,
                                         int length) {
  toml::table* t = as_table(table_);
  if (!t->get(key)) {
    mark(key);
    toml::array a;
    for (double d : def) a.push_back(d);
    t->insert(key, std::move(a));
    return def;
  }
  if (length < 0) return required_numbers(key, 0, SIZE_MAX);
  return required_numbers(key, static_cast<size_t>(length), static_cast<size_t>(length));
}

namespace {

std::string count_range(size_t min_len, size_t max_len) {
  if (min_len == max_len) return std::to_string(min_len);
  if (max_len == SIZE_MAX) return "at least " + std::to_string(min_len);
  return std::to_string(min_len) + " to " + std::to_string(max_len);
}

// The numbers of array `n`, `min_len`..`max_len` of them; `fail` reports.
template <class Fail>
std::vector<double> numbers_of(const toml::node& n, size_t min_len, size_t max_len, Fail fail) {
  auto a = n.as_array();
  if (!a) fail("expected an array of numbers, got " + describe_value(n));
  if (a->size() < min_len || a->size() > max_len)
    fail("expected " + count_range(min_len, max_len) + " numbers, got " + std::to_string(a->size()));
  std::vector<double> out;
  for (const toml::node& e : *a) out.push_back(number_of(e, fail));
  return out;
}

}  // namespace

std::vector<double> ConfigTable::required_numbers(const std::string& key, size_t min_len,
                                                  size_t max_len) {
  mark(key);
  const toml::node* n = as_table(table_)->get(key);
  if (!n) fail_table("missing key " + qualified(key) + " (expected an array of numbers)");
  return numbers_of(*n, min_len, max_len, [&](const std::string& m) { fail(key, m); });
}

std::vector<std::vector<double>> ConfigTable::required_number_rows(const std::string& key,
                                                                   size_t min_rows,
                                                                   size_t max_rows,
                                                                   size_t row_len) {
  mark(key);
  const toml::node* n = as_table(table_)->get(key);
  if (!n) fail_table("missing key " + qualified(key) + " (expected an array of arrays of numbers)");
  auto a = n->as_array();
  if (!a) fail(key, "expected an array of arrays of " + std::to_string(row_len) + " numbers, got " +
                        describe_value(*n));
  if (a->size() < min_rows || a->size() > max_rows)
    fail(key, "expected " + count_range(min_rows, max_rows) + " entries, got " +
                  std::to_string(a->size()));
  std::vector<std::vector<double>> out;
  for (size_t i = 0; i < a->size(); ++i) {
    const toml::node& row = *a->get(i);
    out.push_back(numbers_of(row, row_len, row_len, [&](const std::string& m) {
      const toml::source_region& src = row.source();
      fail_at(static_cast<int>(src.begin.line), static_cast<int>(src.begin.column),
              qualified(key) + "[" + std::to_string(i) + "]: " + m);
    }));
  }
  return out;
}

ConfigTable ConfigTable::table(const std::string& key) {
  mark(key);
  toml::table* t = as_table(table_);
  toml::node* n = t->get(key);
  if (!n) {
    t->insert(key, toml::table{});
    n = t->get(key);
  }
  auto sub = n->as_table();
  if (!sub) fail(key, "expected a table [" + qualified(key) + "], got " + describe_value(*n));
  return ConfigTable(owner_, sub, qualified(key));
}

std::vector<ConfigTable> ConfigTable::tables(const std::string& key) {
  mark(key);
  toml::table* t = as_table(table_);
  toml::node* n = t->get(key);
  std::vector<ConfigTable> out;
  if (!n) return out;
  auto a = n->as_array();
  if (!a || !a->is_array_of_tables())
    fail(key, "expected an array of tables [[" + key + "]], got " + describe_value(*n));
  for (size_t i = 0; i < a->size(); ++i) {
    auto sub = a->get(i)->as_table();
    out.push_back(ConfigTable(owner_, sub, qualified(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

void ConfigTable::finish() const {
  const toml::table* t = as_table(table_);
  const auto& read = owner_->impl_->read[t];
  for (const auto& [k, v] : *t) {
    std::string key(k.str());
    if (read.count(key)) continue;
    std::string expected;
    for (const std::string& r : read) expected += (expected.empty() ? "" : ", ") + r;
    fail(key, expected.empty() ? "unknown key (this table takes none)"
                               : "unknown key (expected one of: " + expected + ")");
  }
}

// --- Config ----------------------------------------------------------------

Config::Config() : impl_(std::make_unique<Impl>()) {}
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;
Config::~Config() = default;

Config Config::from_file(const std::string& path) {
  Config c;
  c.source_ = path;
  c.name_ = path;
  try {
    c.impl_->doc = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << path << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": not valid TOML: " << e.description();
    throw ConfigError(s.str());
  }
  return c;
}

Config Config::from_string(const std::string& text, const std::string& source,
                           Positions positions) {
  Config c;
  c.name_ = source;
  c.positions_ = positions;
  try {
    c.impl_->doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source << ":" << e.source().begin.line;
    if (positions == Positions::line_and_column) s << ":" << e.source().begin.column;
    s << ": not valid TOML: " << e.description();
    throw ConfigError(s.str());
  }
  return c;
}

ConfigTable Config::root() { return ConfigTable(this, &impl_->doc, ""); }

void Config::set(const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment + ": expected KEY=VALUE");
  set(assignment.substr(0, eq), assignment.substr(eq + 1), "--set " + assignment);
}

void Config::set(const std::string& key, const std::string& value, const std::string& label) {
  // Parse the value as TOML; a bare word that is not TOML becomes a string,
  // but what looks like a number and is not one (2.5.1, 2^64) is an error.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error& e) {
    if (!value.empty() && std::string_view("0123456789+-.").find(value[0]) != std::string::npos)
      throw ConfigError(label + ": cannot read " + value + " as a number: " +
                        std::string(e.description()));
    toml::table s;
    s.insert("v", value);
    parsed = std::move(s);
  }

  // Walk the dotted path, creating tables; numbers index arrays of tables.
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError(label + ": empty key segment");
    parts.push_back(p);
  }
  toml::table* t = &impl_->doc;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& p = parts[i];
    toml::node* n = t->get(p);
    const bool next_is_index =
        !parts[i + 1].empty() && parts[i + 1].find_first_not_of("0123456789") == std::string::npos;
    if (!n && next_is_index)
      throw ConfigError(label + ": there is no [[" + p + "]] entry to index");
    if (!n) {
      t->insert(p, toml::table{});
      n = t->get(p);
      impl_->overridden[{t, p}] = label;  // a table only this option made
    }
    if (auto a = n->as_array()) {
      if (i + 2 >= parts.size())
        throw ConfigError(label + ": " + p + " is an array; give an index (" + p + ".0.KEY)");
      const std::string& idx = parts[++i];
      char* end = nullptr;
      long k = std::strtol(idx.c_str(), &end, 10);
      if (*end != '\0' || k < 0 || static_cast<size_t>(k) >= a->size())
        throw ConfigError(label + ": index " + idx + " out of range (" + p + " has " +
                          std::to_string(a->size()) + " entries)");
      auto sub = a->get(static_cast<size_t>(k))->as_table();
      if (!sub) throw ConfigError(label + ": " + p + "." + idx + " is not a table");
      t = sub;
    } else if (auto sub = n->as_table()) {
      t = sub;
    } else {
      throw ConfigError(label + ": " + p + " is not a table");
    }
  }
  const std::string& last = parts.back();
  t->insert_or_assign(last, *parsed.get("v"));
  impl_->overridden[{t, last}] = label;
}

namespace {

// A float as TOML: format_number's shortest text that reads back exactly,
// with ".0" added where it would read back as an integer ("1" -> "1.0").
std::string toml_float(double v) {
  std::string t = format_number(v);
  if (t.find_first_of(".en") == std::string::npos) t += ".0";  // 'n': inf, nan
  return t;
}

// Replaces every float under `node` by the string PREFIX<index>@, its value
// kept in `floats[index]`.
void floats_to_placeholders(toml::node& node, const std::string& prefix, std::vector<double>& floats) {
  auto placeholder = [&](const toml::node& n) {
    floats.push_back(*n.value<double>());
    return prefix + std::to_string(floats.size() - 1) + "@";
  };
  if (toml::table* t = node.as_table()) {
    std::vector<std::string> keys;
    for (auto&& [key, value] : *t)
      if (value.is_floating_point()) keys.emplace_back(key.str());
      else floats_to_placeholders(value, prefix, floats);
    for (const std::string& k : keys) t->insert_or_assign(k, placeholder(*t->get(k)));
  } else if (toml::array* a = node.as_array()) {
    for (size_t i = 0; i < a->size(); ++i) {
      if ((*a)[i].is_floating_point())
        a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(i), placeholder((*a)[i]));
      else
        floats_to_placeholders((*a)[i], prefix, floats);
    }
  }
}

}  // namespace

std::string Config::to_toml() const {
  // toml++ writes floats with 17 digits (p_md = 0.69999999999999996); we
  // want the shortest text that reads back exactly (p_md = 0.7), as in every
  // other place that prints a number. toml++ has no hook for it, so each
  // float is written as a placeholder string, then replaced by its text.
  auto write = [](const toml::table& t) {
    std::ostringstream s;
    s << toml::toml_formatter(t, toml::format_flags::allow_literal_strings);
    return s.str();
  };
  // Placeholders are short ("@12@"), about as wide as the numbers, so that
  // toml++ breaks arrays over lines as it would for the numbers; the prefix
  // grows until the document's own text does not contain it.
  std::string prefix = "@";
  const std::string plain = write(impl_->doc);
  while (plain.find(prefix) != std::string::npos) prefix += "-";
  toml::table copy = impl_->doc;
  std::vector<double> floats;
  floats_to_placeholders(copy, prefix, floats);
  std::string text = write(copy);
  std::string out;
  out.reserve(text.size());
  size_t pos = 0;
  for (size_t at; (at = text.find(prefix, pos)) != std::string::npos;) {
    // The placeholder is a quoted string: drop its quotes too.
    size_t end = text.find('@', at + prefix.size());
    size_t index = std::stoul(text.substr(at + prefix.size(), end - at - prefix.size()));
    out.append(text, pos, at - 1 - pos);
    out += toml_float(floats.at(index));
    pos = end + 2;
  }
  out.append(text, pos);
  return out;
}

int64_t parse_integer_option(const std::string& label, const std::string& value, int64_t lo,
                             int64_t hi) {
  Config c = Config::from_string("", label);
  c.set("value", value, label);
  return c.root().required_integer("value", lo, hi);
}

std::string Config::resolve_path(const std::string& path) const {
  namespace fs = std::filesystem;
  fs::path p(path);
  if (p.is_absolute() || source_.empty()) return path;
  fs::path beside = fs::path(source_).parent_path() / p;
  if (fs::exists(beside)) return beside.lexically_normal().string();
  return path;  // relative to the working directory
}

}  // namespace sbb

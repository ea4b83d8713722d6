// sbb/config.cpp: Config and ConfigTable over toml++.
#include "sbb/config.h"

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
  // Keys set from the command line, per table: label for errors.
  std::map<std::pair<const toml::table*, std::string>, std::string> overridden;
};

namespace {

toml::table* as_table(void* t) { return static_cast<toml::table*>(t); }

std::string describe_type(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

// --- ConfigTable ----------------------------------------------------------

void ConfigTable::mark(const std::string& key) const {
  owner_->impl_->read[as_table(table_)].insert(key);
}

bool ConfigTable::has(const std::string& key) const {
  return as_table(table_)->contains(key);
}

void ConfigTable::fail(const std::string& key, const std::string& message) const {
  const toml::table* t = as_table(table_);
  std::string full = path_.empty() ? key : path_ + "." + key;
  auto o = owner_->impl_->overridden.find({t, key});
  if (o != owner_->impl_->overridden.end())
    throw ConfigError(o->second + ": " + message);
  std::ostringstream where;
  const toml::node* n = t->get(key);
  const toml::source_region& src = n ? n->source() : t->source();
  std::string file = owner_->name_.empty() ? std::string("<config>") : owner_->name_;
  where << file;
  if (src.begin.line > 0) where << ":" << src.begin.line << ":" << src.begin.column;
  throw ConfigError(where.str() + ": " + full + ": " + message);
}

void ConfigTable::set_integer(const std::string& key, int64_t value) {
  as_table(table_)->insert_or_assign(key, value);
}

void ConfigTable::set_string(const std::string& key, const std::string& value) {
  as_table(table_)->insert_or_assign(key, value);
}

double ConfigTable::number(const std::string& key, double def, double lo, double hi) {
  mark(key);
  toml::table* t = as_table(table_);
  const toml::node* n = t->get(key);
  if (!n) {
    t->insert(key, def);
    return def;
  }
  double v = 0;
  if (auto i = n->as_integer()) v = static_cast<double>(i->get());
  else if (auto f = n->as_floating_point()) v = f->get();
  else fail(key, "expected a number, got " + describe_type(*n));
  if (!std::isfinite(v) || v < lo || v > hi)
    fail(key, "expected a number in [" + format_number(lo) + ", " + format_number(hi) +
                  "], got " + format_number(v));
  return v;
}

int64_t ConfigTable::integer(const std::string& key, int64_t def, int64_t lo, int64_t hi) {
  mark(key);
  toml::table* t = as_table(table_);
  const toml::node* n = t->get(key);
  if (!n) {
    t->insert(key, def);
    return def;
  }
  auto i = n->as_integer();
  if (!i) fail(key, "expected an integer, got " + describe_type(*n));
  int64_t v = i->get();
  if (v < lo || v > hi)
    fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + std::to_string(v));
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
  if (!b) fail(key, "expected true or false, got " + describe_type(*n));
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
  if (!s) fail(key, "expected a string, got " + describe_type(*n));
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

std::vector<double> ConfigTable::numbers(const std::string& key, const std::vector<double>& def,
                                         int length) {
  mark(key);
  toml::table* t = as_table(table_);
  const toml::node* n = t->get(key);
  if (!n) {
    toml::array a;
    for (double d : def) a.push_back(d);
    t->insert(key, std::move(a));
    return def;
  }
  auto a = n->as_array();
  if (!a) fail(key, "expected an array of numbers, got " + describe_type(*n));
  std::vector<double> out;
  for (const auto& e : *a) {
    if (auto i = e.as_integer()) out.push_back(static_cast<double>(i->get()));
    else if (auto f = e.as_floating_point()) out.push_back(f->get());
    else fail(key, "expected an array of numbers, found " + describe_type(e) + " in it");
    if (!std::isfinite(out.back())) fail(key, "expected finite numbers");
  }
  if (length >= 0 && static_cast<int>(out.size()) != length)
    fail(key, "expected " + std::to_string(length) + " numbers, got " +
                  std::to_string(out.size()));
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
  if (!sub) fail(key, "expected a table, got " + describe_type(*n));
  return ConfigTable(owner_, sub, path_.empty() ? key : path_ + "." + key);
}

std::vector<ConfigTable> ConfigTable::tables(const std::string& key) {
  mark(key);
  toml::table* t = as_table(table_);
  toml::node* n = t->get(key);
  std::vector<ConfigTable> out;
  if (!n) return out;
  auto a = n->as_array();
  if (!a) fail(key, "expected an array of tables ([[" + key + "]]), got " + describe_type(*n));
  for (size_t i = 0; i < a->size(); ++i) {
    auto sub = a->get(i)->as_table();
    if (!sub) fail(key, "expected an array of tables, element " + std::to_string(i) + " is " +
                            describe_type(*a->get(i)));
    std::string p = (path_.empty() ? key : path_ + "." + key) + "[" + std::to_string(i) + "]";
    out.push_back(ConfigTable(owner_, sub, p));
  }
  return out;
}

void ConfigTable::finish() const {
  const toml::table* t = as_table(table_);
  const auto& read = owner_->impl_->read[t];
  for (const auto& [k, v] : *t) {
    std::string key(k.str());
    if (!read.count(key)) fail(key, "unknown key");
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
    s << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw ConfigError(s.str());
  }
  return c;
}

Config Config::from_string(const std::string& text, const std::string& source) {
  Config c;
  c.name_ = source;
  try {
    c.impl_->doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw ConfigError(s.str());
  }
  return c;
}

ConfigTable Config::root() { return ConfigTable(this, &impl_->doc, ""); }

void Config::set(const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment + ": expected KEY=VALUE");
  std::string key = assignment.substr(0, eq);
  std::string value = assignment.substr(eq + 1);
  std::string label = "--set " + key;

  // Parse the value as TOML; a bare word that is not TOML becomes a string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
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

std::string Config::to_toml() const {
  std::ostringstream s;
  // Floats at full precision (17 digits): a resumed run is rebuilt from this
  // text and must read back the same doubles.
  s << toml::toml_formatter(impl_->doc, toml::format_flags::allow_literal_strings);
  return s.str();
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

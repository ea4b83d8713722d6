// sbb/config.h: reading an experiment's TOML configuration with errors that
// name the key and its place in the file. A Config owns the parsed document;
// ConfigTable is a view of one table that hands out typed values, fills in
// defaults for missing keys (so the document becomes the effective
// configuration) and, on finish(), rejects any key nobody read.
//
//   Config cfg = Config::from_file("layered.toml");
//   ConfigTable sbb = cfg.root().table("sbb");
//   int omega = sbb.integer("omega", 10, 2, 1000);   // default, range
//   sbb.finish();                                    // unknown keys -> error
//
// toml++ stays inside config.cpp; this header is cheap to include.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sbb {

// A configuration error. what() reads "FILE:LINE:COL: KEY: message", or
// "--set KEY: message" for command-line overrides.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Config;

// A view of one TOML table. Cheap to copy; valid while its Config lives.
class ConfigTable {
 public:
  // Typed getters. A missing key takes the default, which is written into
  // the document; a present key of the wrong type or out of [lo, hi] throws
  // ConfigError naming the key and its position.
  double number(const std::string& key, double def, double lo, double hi);
  int64_t integer(const std::string& key, int64_t def, int64_t lo, int64_t hi);
  bool boolean(const std::string& key, bool def);
  std::string string(const std::string& key, const std::string& def);
  // A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& choices);
  // An array of numbers (of any length if `length` < 0).
  std::vector<double> numbers(const std::string& key, const std::vector<double>& def,
                              int length = -1);

  // Optional values: no default is written when the key is absent.
  bool has(const std::string& key) const;

  // Overwrites an integer value (for command-line caps such as
  // --generations), so that the effective configuration shows it.
  void set_integer(const std::string& key, int64_t value);
  // The same for a string (for paths resolved to absolute ones).
  void set_string(const std::string& key, const std::string& value);

  // A sub-table, created empty if absent. Throws if `key` is not a table.
  ConfigTable table(const std::string& key);
  // An array of tables ([[key]]); empty if absent.
  std::vector<ConfigTable> tables(const std::string& key);

  // Throws ConfigError for the first key of this table that no getter read
  // ("unknown key"), naming its position. Sub-tables check themselves.
  void finish() const;

  // An error about `key` of this table, with its position when known.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  // The dotted path of this table ("sbb", "phase[1]").
  const std::string& path() const { return path_; }

 private:
  friend class Config;
  ConfigTable(Config* owner, void* table, std::string path)
      : owner_(owner), table_(table), path_(std::move(path)) {}
  void mark(const std::string& key) const;

  Config* owner_ = nullptr;
  void* table_ = nullptr;  // toml::table*
  std::string path_;
};

// A parsed configuration document.
class Config {
 public:
  // Parses a file; syntax errors throw ConfigError with file:line:col.
  static Config from_file(const std::string& path);
  // Parses text; `source` names it in errors.
  static Config from_string(const std::string& text, const std::string& source);

  Config(Config&&) noexcept;
  Config& operator=(Config&&) noexcept;
  ~Config();

  // The root table.
  ConfigTable root();

  // Applies one "KEY=VALUE" override. KEY is dotted; a number in the path
  // indexes an array of tables ("phase.1.generations=10"). VALUE is TOML
  // ("12", "0.5", "true", "\"box2d\"", "[1, 2]"); a bare word that is not
  // TOML is taken as a string. Errors name "--set KEY".
  void set(const std::string& assignment);

  // The effective configuration as TOML text (defaults filled in for every
  // key that was read).
  std::string to_toml() const;

  // The file the document came from ("" for strings) and its folder, against
  // which relative paths in it are resolved.
  const std::string& source() const { return source_; }
  std::string resolve_path(const std::string& path) const;

 private:
  friend class ConfigTable;
  Config();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string source_;  // the file, for resolving relative paths ("" for strings)
  std::string name_;    // what errors call the document
};

}  // namespace sbb

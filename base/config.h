// base/config.h: reading an experiment's TOML configuration with errors that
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
// The same reader serves experiment configurations and the TOML world files
// of worlds/ (truck worlds): required keys, open lower bounds, arrays of
// number rows, and errors "FILE:LINE: KEY: message" for world files.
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
// "--set KEY=VALUE: message" (or "--seed VALUE: message", ...) for values
// that came from the command line.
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
  // `open_lo` excludes lo: (lo, hi].
  double number(const std::string& key, double def, double lo, double hi, bool open_lo = false);
  int64_t integer(const std::string& key, int64_t def, int64_t lo, int64_t hi);
  bool boolean(const std::string& key, bool def);
  std::string string(const std::string& key, const std::string& def);
  // A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& choices);
  // An array of numbers (of any length if `length` < 0).
  std::vector<double> numbers(const std::string& key, const std::vector<double>& def,
                              int length = -1);

  // Required values: a missing key is an error at the table's position,
  // "missing key T.KEY (expected ...)".
  double required_number(const std::string& key, double lo, double hi, bool open_lo = false);
  int64_t required_integer(const std::string& key, int64_t lo, int64_t hi);
  // An array of `min_len`..`max_len` finite numbers.
  std::vector<double> required_numbers(const std::string& key, size_t min_len, size_t max_len);
  // An array of `min_rows`..`max_rows` arrays of exactly `row_len` finite
  // numbers (polygon vertices); errors name the row ("KEY[2]").
  std::vector<std::vector<double>> required_number_rows(const std::string& key, size_t min_rows,
                                                        size_t max_rows, size_t row_len);

  // A required path to an existing file, resolved like Config::resolve_path;
  // if there is none, the error names every place tried ("cannot find the
  // maze file \"x.maze\": tried /a/b/x.maze (beside t.toml), /c/x.maze (the
  // working directory)"). `what` names the file ("the maze file").
  std::string existing_file(const std::string& key, const std::string& what,
                            const std::string& example);

  // Optional values: no default is written when the key is absent.
  bool has(const std::string& key) const;
  // The same, and marks the key as known to finish() (for keys that are
  // read only in some cases, such as a wall's x/y or polygon).
  bool has_known(const std::string& key);
  // The 1-based line of `key` (of the table's header if `key` is absent or
  // ""), 0 if unknown.
  int line(const std::string& key = "") const;

  // Overwrites an integer value (for command-line caps such as
  // --generations), so that the effective configuration shows it.
  void set_integer(const std::string& key, int64_t value);
  // The same for a string (for paths resolved to absolute ones).
  void set_string(const std::string& key, const std::string& value);
  // True if the command line (--set or a shorthand) set `key`.
  bool overridden(const std::string& key) const;
  // Removes `key` (a key that a command-line override made meaningless),
  // so that the effective configuration does not show it.
  void erase(const std::string& key);

  // A sub-table, created empty if absent. Throws if `key` is not a table.
  ConfigTable table(const std::string& key);
  // An array of tables ([[key]]); empty if absent.
  std::vector<ConfigTable> tables(const std::string& key);

  // Throws ConfigError for the first key of this table that no getter read
  // ("KEY: unknown key (expected one of: ...)"), naming its position.
  // Sub-tables check themselves.
  void finish() const;

  // An error about `key` of this table, with its position when known.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  // An error about the table as a whole, at its header's position.
  [[noreturn]] void fail_table(const std::string& message) const;

  // The dotted path of this table ("sbb", "phase[1]").
  const std::string& path() const { return path_; }
  // `key` qualified by that path ("sbb.omega").
  std::string qualified(const std::string& key) const;

 private:
  friend class Config;
  ConfigTable(Config* owner, void* table, std::string path)
      : owner_(owner), table_(table), path_(std::move(path)) {}
  void mark(const std::string& key) const;
  [[noreturn]] void fail_at(int line, int column, const std::string& message) const;

  Config* owner_ = nullptr;
  void* table_ = nullptr;  // toml::table*
  std::string path_;
};

// How errors give positions: "FILE:LINE:COL" (experiment configurations)
// or "FILE:LINE" (world files, whose errors are worlds::WorldError's).
enum class Positions { line_and_column, line };

// Reads one command-line value as a TOML integer in [lo, hi], with the
// messages of ConfigTable::integer under `label` ("--generations 0:
// expected an integer in [1, ...], got 0"). For options that stand for a
// rule rather than a key.
int64_t parse_integer_option(const std::string& label, const std::string& value, int64_t lo,
                             int64_t hi);

// A parsed configuration document.
class Config {
 public:
  // Parses a file; syntax errors throw ConfigError with file:line:col.
  static Config from_file(const std::string& path);
  // Parses text; `source` names it in errors.
  static Config from_string(const std::string& text, const std::string& source,
                            Positions positions = Positions::line_and_column);

  Config(Config&&) noexcept;
  Config& operator=(Config&&) noexcept;
  ~Config();

  // The root table.
  ConfigTable root();

  // Applies one "KEY=VALUE" override. KEY is dotted; a number in the path
  // indexes an array of tables ("phase.1.generations=10"). VALUE is TOML
  // ("12", "0.5", "true", "\"box2d\"", "[1, 2]"); a bare word that is not
  // TOML is taken as a string. Errors about the key, and unknown keys it
  // creates, name "--set KEY=VALUE".
  void set(const std::string& assignment);
  // The same for one value given by a shorthand option: errors name
  // `label` ("--seed -3: expected an integer in [0, ...], got -3"), so the
  // option is checked by the very rule that checks the key.
  void set(const std::string& key, const std::string& value, const std::string& label);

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
  Positions positions_ = Positions::line_and_column;
};

}  // namespace sbb

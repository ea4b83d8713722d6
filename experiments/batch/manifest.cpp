// experiments/batch/manifest.cpp: writing, reading and printing batch.toml;
// seed lists; differences between effective configurations.
#include "experiments/batch/manifest.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

#include "base/fs.h"
#include "runfile/run_file.h"

namespace batch {

const char* to_string(TrialState s) {
  switch (s) {
    case TrialState::pending: return "pending";
    case TrialState::running: return "running";
    case TrialState::done: return "done";
    case TrialState::failed: return "failed";
  }
  return "?";
}

TrialState trial_state_from(const std::string& name, const std::string& what) {
  for (TrialState s : {TrialState::pending, TrialState::running, TrialState::done, TrialState::failed})
    if (name == to_string(s)) return s;
  throw std::runtime_error(what + ": unknown trial state \"" + name +
                           "\" (expected pending, running, done or failed)");
}

std::string Trial::run_file() const { return config + "-seed" + std::to_string(seed) + ".h5"; }

Trial* Manifest::find(const std::string& name, uint64_t seed) {
  for (Trial& t : trials)
    if (t.config == name && t.seed == seed) return &t;
  return nullptr;
}

const ConfigEntry* Manifest::config(const std::string& name) const {
  for (const ConfigEntry& c : configs)
    if (c.name == name) return &c;
  return nullptr;
}

// --- writing -------------------------------------------------------------------

namespace {

// A multi-line literal string when the text allows one (readable), else a
// basic string.
std::string block(const std::string& s) {
  if (s.find("'''") != std::string::npos || s.find('\r') != std::string::npos)
    return base::toml_string(s);
  return "'''\n" + s + (s.empty() || s.back() == '\n' ? "" : "\n") + "'''";
}

// Exact and short: the shortest of %.15g/%.17g that reads back the same.
std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stays a TOML float
  return s;
}

}  // namespace

std::string to_toml(const Manifest& m) {
  std::ostringstream o;
  o << "# The manifest of an `sbb batch` (docs/batch.md). Written by sbb batch, atomically;\n"
       "# `sbb batch --status DIR` prints it as a table, `--status DIR --json` as JSON.\n";
  o << "format = 1\n";
  o << "command = " << base::toml_string(m.command) << "\n";
  o << "sets = [";
  for (size_t i = 0; i < m.sets.size(); ++i) o << (i ? ", " : "") << base::toml_string(m.sets[i]);
  o << "]\n";
  o << "generation_cap = " << m.generation_cap << "\n";
  std::vector<uint64_t> seeds;
  for (const Trial& t : m.trials) seeds.push_back(t.seed);
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  o << "seeds = " << base::toml_string(format_seeds(seeds)) << "\n";
  o << "updated = " << base::toml_string(m.updated) << "\n";
  for (const ConfigEntry& c : m.configs) {
    o << "\n[[config]]\n";
    o << "name = " << base::toml_string(c.name) << "\n";
    o << "file = " << base::toml_string(c.file) << "\n";
    o << "generations = " << c.generations << "\n";
    o << "expected_cost = " << number(c.expected_cost) << "\n";
    o << "effective = " << block(c.effective) << "\n";
  }
  for (const Trial& t : m.trials) {
    o << "\n[[trial]]\n";
    o << "config = " << base::toml_string(t.config) << "\n";
    o << "seed = " << t.seed << "\n";
    o << "state = " << base::toml_string(to_string(t.state)) << "\n";
    o << "run_file = " << base::toml_string(t.run_file()) << "\n";
    o << "attempts = " << t.attempts << "\n";
    if (!t.reason.empty()) o << "reason = " << base::toml_string(t.reason) << "\n";
    if (t.state == TrialState::running) {
      o << "phase = " << t.phase << "\n";
      o << "generation = " << t.generation << "\n";
    }
    if (t.state == TrialState::done) {
      o << "champion_host = " << t.champion_host << "\n";
      o << "validation_solved = " << t.validation_solved << "\n";
      o << "validation_points = " << t.validation_points << "\n";
      o << "validation_mean_G = " << number(t.validation_mean_G) << "\n";
      o << "test_solved = " << t.test_solved << "\n";
      o << "test_points = " << t.test_points << "\n";
      o << "test_mean_G = " << number(t.test_mean_G) << "\n";
    }
    if (t.attempts > 0) {
      o << "seconds = " << number(t.seconds) << "\n";
      o << "where = " << base::toml_string(t.where) << "\n";
    }
  }
  return o.str();
}

// --- reading -------------------------------------------------------------------

namespace {

template <class T>
T get(const toml::table& t, const std::string& key, const std::string& where, T fallback,
      bool required) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) throw std::runtime_error(where + ": missing key \"" + key + "\"");
    return fallback;
  }
  std::optional<T> v = n->value<T>();
  if (!v) throw std::runtime_error(where + ": key \"" + key + "\" has the wrong type");
  return *v;
}

}  // namespace

Manifest manifest_from_toml(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw std::runtime_error(msg.str());
  }
  Manifest m;
  const int64_t format = get<int64_t>(root, "format", source, 0, true);
  if (format != 1)
    throw std::runtime_error(source + ": manifest format " + std::to_string(format) +
                             ", this sbb reads format 1");
  m.command = get<std::string>(root, "command", source, "", false);
  m.generation_cap = get<int64_t>(root, "generation_cap", source, -1, false);
  m.updated = get<std::string>(root, "updated", source, "", false);
  if (const toml::array* sets = root["sets"].as_array())
    for (const toml::node& s : *sets)
      if (auto v = s.value<std::string>()) m.sets.push_back(*v);
  if (const toml::array* cs = root["config"].as_array()) {
    for (size_t i = 0; i < cs->size(); ++i) {
      const toml::table* t = (*cs)[i].as_table();
      const std::string where = source + ": config[" + std::to_string(i) + "]";
      if (!t) throw std::runtime_error(where + ": expected a table");
      ConfigEntry c;
      c.name = get<std::string>(*t, "name", where, "", true);
      c.file = get<std::string>(*t, "file", where, "", false);
      c.generations = get<int64_t>(*t, "generations", where, 0, false);
      c.expected_cost = get<double>(*t, "expected_cost", where, 0.0, false);
      c.effective = get<std::string>(*t, "effective", where, "", true);
      m.configs.push_back(std::move(c));
    }
  }
  if (const toml::array* ts = root["trial"].as_array()) {
    for (size_t i = 0; i < ts->size(); ++i) {
      const toml::table* t = (*ts)[i].as_table();
      const std::string where = source + ": trial[" + std::to_string(i) + "]";
      if (!t) throw std::runtime_error(where + ": expected a table");
      Trial r;
      r.config = get<std::string>(*t, "config", where, "", true);
      const int64_t seed = get<int64_t>(*t, "seed", where, 0, true);
      if (seed < 0) throw std::runtime_error(where + ": seed must be >= 0");
      r.seed = static_cast<uint64_t>(seed);
      r.state = trial_state_from(get<std::string>(*t, "state", where, "", true), where);
      r.reason = get<std::string>(*t, "reason", where, "", false);
      r.attempts = static_cast<int>(get<int64_t>(*t, "attempts", where, 0, false));
      r.phase = static_cast<int>(get<int64_t>(*t, "phase", where, 0, false));
      r.generation = get<int64_t>(*t, "generation", where, 0, false);
      r.champion_host = get<int64_t>(*t, "champion_host", where, -1, false);
      r.validation_solved = static_cast<int>(get<int64_t>(*t, "validation_solved", where, 0, false));
      r.validation_points = static_cast<int>(get<int64_t>(*t, "validation_points", where, 0, false));
      r.validation_mean_G = get<double>(*t, "validation_mean_G", where, 0.0, false);
      r.test_solved = static_cast<int>(get<int64_t>(*t, "test_solved", where, 0, false));
      r.test_points = static_cast<int>(get<int64_t>(*t, "test_points", where, 0, false));
      r.test_mean_G = get<double>(*t, "test_mean_G", where, 0.0, false);
      r.seconds = get<double>(*t, "seconds", where, 0.0, false);
      r.where = get<std::string>(*t, "where", where, "", false);
      if (!m.config(r.config))
        throw std::runtime_error(where + ": config \"" + r.config + "\" has no [[config]] table");
      m.trials.push_back(std::move(r));
    }
  }
  return m;
}

std::string manifest_path(const std::string& dir) {
  return (std::filesystem::path(dir) / "batch.toml").string();
}

Manifest read_manifest(const std::string& dir) {
  const std::string path = manifest_path(dir);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the batch manifest");
  std::stringstream ss;
  ss << in.rdbuf();
  return manifest_from_toml(ss.str(), path);
}

void write_manifest(const std::string& dir, Manifest m) {
  m.updated = runfile::utc_now();
  base::write_file_atomically(manifest_path(dir), to_toml(m));
}

// --- printing ------------------------------------------------------------------

void print_status(const Manifest& m, std::ostream& out) {
  size_t wname = 6;
  for (const Trial& t : m.trials) wname = std::max(wname, t.config.size());
  char line[512];
  std::snprintf(line, sizeof line, "%-*s %6s  %-8s %8s %12s %8s %12s %9s  %s\n",
                static_cast<int>(wname), "config", "seed", "state", "valid", "valid G", "test",
                "test G", "time", "where / reason");
  out << line;
  int counts[4] = {0, 0, 0, 0};
  double seconds = 0;
  for (const Trial& t : m.trials) {
    counts[static_cast<int>(t.state)] += 1;
    seconds += t.seconds;
    std::string valid = "-", vg = "-", test = "-", tg = "-";
    if (t.state == TrialState::done) {
      valid = std::to_string(t.validation_solved) + "/" + std::to_string(t.validation_points);
      test = std::to_string(t.test_solved) + "/" + std::to_string(t.test_points);
      char b[32];
      std::snprintf(b, sizeof b, "%.4f", t.validation_mean_G);
      vg = b;
      std::snprintf(b, sizeof b, "%.4f", t.test_mean_G);
      tg = b;
    }
    std::string note = t.where;
    if (t.state == TrialState::running)
      note = "phase " + std::to_string(t.phase) + " gen " + std::to_string(t.generation) +
             (t.where.empty() ? "" : ", " + t.where);
    if (!t.reason.empty()) note += (note.empty() ? "" : ": ") + t.reason;
    char time[32] = "-";
    if (t.attempts > 0) std::snprintf(time, sizeof time, "%.1fs", t.seconds);
    std::snprintf(line, sizeof line, "%-*s %6llu  %-8s %8s %12s %8s %12s %9s  %s\n",
                  static_cast<int>(wname), t.config.c_str(),
                  static_cast<unsigned long long>(t.seed), to_string(t.state), valid.c_str(),
                  vg.c_str(), test.c_str(), tg.c_str(), time, note.c_str());
    out << line;
  }
  out << m.trials.size() << " trials: " << counts[2] << " done, " << counts[1] << " running, "
      << counts[0] << " pending, " << counts[3] << " failed";
  std::snprintf(line, sizeof line, "; %.0f s of trial time", seconds);
  out << line << "\n";
}

void print_status_json(const Manifest& m, std::ostream& out) {
  nlohmann::ordered_json j;
  j["format"] = 1;  // as batch.toml's
  j["command"] = m.command;
  j["sets"] = m.sets;
  j["generation_cap"] = m.generation_cap;
  std::vector<uint64_t> seeds;
  for (const Trial& t : m.trials) seeds.push_back(t.seed);
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  j["seeds"] = format_seeds(seeds);
  j["updated"] = m.updated;
  j["configs"] = nlohmann::ordered_json::array();
  for (const ConfigEntry& c : m.configs)
    j["configs"].push_back({{"name", c.name}, {"file", c.file}, {"generations", c.generations},
                            {"expected_cost", c.expected_cost}, {"effective", c.effective}});
  j["trials"] = nlohmann::ordered_json::array();
  for (const Trial& t : m.trials) {
    nlohmann::ordered_json r = {{"config", t.config},     {"seed", t.seed},
                                {"state", to_string(t.state)}, {"run_file", t.run_file()},
                                {"attempts", t.attempts}, {"reason", t.reason},
                                {"seconds", t.seconds},   {"where", t.where}};
    if (t.state == TrialState::running) {
      r["phase"] = t.phase;
      r["generation"] = t.generation;
    }
    if (t.state == TrialState::done) {
      r["champion_host"] = t.champion_host;
      r["validation"] = {{"solved", t.validation_solved}, {"points", t.validation_points},
                         {"mean_G", t.validation_mean_G}};
      r["test"] = {{"solved", t.test_solved}, {"points", t.test_points}, {"mean_G", t.test_mean_G}};
    }
    j["trials"].push_back(std::move(r));
  }
  out << j.dump(2) << "\n";
}

// --- seeds -----------------------------------------------------------------------

std::vector<uint64_t> parse_seeds(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return std::runtime_error("--seeds \"" + text + "\": " + why +
                              " (expected a seed list such as 5, 1-60 or 1,3,9)");
  };
  auto number = [&](const std::string& s) -> uint64_t {
    if (s.empty() || s.size() > 18 || s.find_first_not_of("0123456789") != std::string::npos)
      throw bad("\"" + s + "\" is not a non-negative integer");
    return std::stoull(s);
  };
  std::vector<uint64_t> seeds;
  if (text.empty()) throw bad("empty");
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const size_t dash = item.find('-');
    if (dash == std::string::npos) {
      seeds.push_back(number(item));
      continue;
    }
    const uint64_t a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
    if (b < a) throw bad("the range " + item + " is empty");
    if (b - a >= 1000000) throw bad("the range " + item + " has more than a million seeds");
    for (uint64_t s = a; s <= b; ++s) seeds.push_back(s);
  }
  if (!text.empty() && text.back() == ',') throw bad("a trailing comma");
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  return seeds;
}

std::string format_seeds(const std::vector<uint64_t>& seeds) {
  std::string out;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!out.empty()) out += ",";
    out += std::to_string(seeds[i]);
    if (j > i) out += "-" + std::to_string(seeds[j]);
    i = j + 1;
  }
  return out;
}

// --- configuration differences ---------------------------------------------------

namespace {

void flatten(const toml::node& node, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (const toml::table* t = node.as_table()) {
    for (const auto& [k, v] : *t) flatten(v, prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str()), out);
    return;
  }
  if (const toml::array* a = node.as_array(); a && a->is_array_of_tables()) {
    for (size_t i = 0; i < a->size(); ++i) flatten((*a)[i], prefix + "." + std::to_string(i), out);
    return;
  }
  std::ostringstream s;
  if (const toml::array* a = node.as_array()) s << *a;
  else node.visit([&](const auto& v) { s << v; });
  out[prefix] = s.str();
}

std::map<std::string, std::string> flat(const std::string& text, const std::string& what) {
  std::map<std::string, std::string> out;
  try {
    flatten(toml::parse(text, what), "", out);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(what + ": not TOML: " + std::string(e.description()));
  }
  for (const char* k : {"run.seed", "run.threads", "run.out"}) out.erase(k);
  return out;
}

}  // namespace

std::vector<std::string> config_differences(const std::string& batch_text,
                                            const std::string& now_text) {
  const auto a = flat(batch_text, "the batch's configuration");
  const auto b = flat(now_text, "the configuration");
  std::vector<std::string> diffs;
  for (const auto& [k, v] : a) {
    auto it = b.find(k);
    if (it == b.end()) diffs.push_back(k + ": " + v + " in the batch, absent now");
    else if (it->second != v) diffs.push_back(k + ": " + v + " in the batch, " + it->second + " now");
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) diffs.push_back(k + ": absent in the batch, " + v + " now");
  return diffs;
}

}  // namespace batch

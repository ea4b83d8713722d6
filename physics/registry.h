// physics/registry.h: the table of task domains, by name. Each domain lives in
// its own folder under physics/ and adds one line to registry.cpp; the
// learner (sbb/) and the CLI never name a domain.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "base/config.h"
#include "sbb/environment.h"

namespace physics {

// A trajectory to draw over a world: raw states (Task::raw_state_names()
// order) and, per state, a label (the meta action in use, or -1) that picks
// its colour.
struct Trajectory {
  std::vector<std::vector<double>> states;
  std::vector<int> labels;
  std::vector<std::string> label_names;  // legend, indexed by label
  std::string title;                     // drawn above the picture ("" = none)
  // Positions marked without a path (a map of starts, `sbb evaluate
  // --points test --draw`): x and y in raw-state units, each good (a filled
  // green dot) or not (a red cross), with the legend's words for both.
  struct Mark {
    double x = 0, y = 0;
    bool good = false;
  };
  std::vector<Mark> marks = {};
  std::string good_name = "solved", bad_name = "not solved";
};

// Options of `sbb step`: replay a list of atomic actions from a start.
struct StepOptions {
  std::string world;             // world file
  std::string plant;             // plant name ("" = the domain's default)
  std::vector<double> start;     // domain-defined start values
  std::vector<int> actions;      // atomic actions, in order
  std::string actions_name;      // where they came from ("<stdin>", a file), for errors
  std::vector<int> action_lines; // 1-based line of each action there (empty: unknown)
};

// Throws std::runtime_error unless every action of `o` is one of
// 0..n-1, naming the line: "<stdin>:2: action 7 is not one of 0..4 (0 = +x,
// ...)". `meanings` describes the actions ("0 = +x, 1 = +y, ...").
inline void check_step_actions(const StepOptions& o, int n, const std::string& meanings) {
  for (size_t i = 0; i < o.actions.size(); ++i) {
    if (o.actions[i] >= 0 && o.actions[i] < n) continue;
    std::string where = "--actions: ";
    if (i < o.action_lines.size())
      where = (o.actions_name.empty() ? std::string("--actions") : o.actions_name) + ":" +
              std::to_string(o.action_lines[i]) + ": ";
    else
      where += "entry " + std::to_string(i + 1) + ": ";
    throw std::runtime_error(where + "action " + std::to_string(o.actions[i]) + " is not one of 0.." +
                             std::to_string(n - 1) + " (" + meanings + ")");
  }
}


struct Domain {
  std::string_view name;     // "pinball"
  std::string_view summary;  // one line for --help

  // True if `world` is a file of this domain (by extension or content).
  bool (*recognizes)(const std::filesystem::path& world);

  // Builds the task from the experiment's [domain] table (world, plant and
  // the domain's own keys; relative paths resolved against the config file).
  // Reads every key it knows; the caller calls finish() for unknown keys.
  std::unique_ptr<sbb::Task> (*make_task)(sbb::ConfigTable& domain, const sbb::Config& cfg);

  // `sbb world check FILE`: validates and prints a summary to `out`,
  // warnings to `err`. Throws std::runtime_error (file:line: message) on an
  // invalid world.
  void (*check_world)(const std::filesystem::path& world, std::ostream& out, std::ostream& err);

  // `sbb world draw FILE -o OUT.png|OUT.svg`, optionally with a trajectory.
  void (*draw_world)(const std::filesystem::path& world, const std::filesystem::path& out,
                     const Trajectory* trajectory);

  // `sbb step`: prints the CSV of the episode to `out`, warnings to `err`.
  void (*step)(const StepOptions& options, std::ostream& out, std::ostream& err);
};

// Every registered domain, in registration order.
std::span<const Domain> domains();

// The domain called `name`; throws std::runtime_error listing the names.
const Domain& find_domain(std::string_view name);

// The task an experiment configures: [domain] name selects the domain
// (a ConfigError naming the key and the known domains if it is missing or
// unknown), its make_task reads the table, and finish() rejects unknown
// keys. The one way every tool builds a task from a configuration.
std::unique_ptr<sbb::Task> make_task(sbb::Config& cfg);

// The domain whose recognizes() accepts `world`; throws if none does.
const Domain& domain_for_world(const std::filesystem::path& world);

}  // namespace physics

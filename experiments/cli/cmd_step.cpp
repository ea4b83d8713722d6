// experiments/cli/cmd_step.cpp: `sbb step`: atomic actions played from a
// start on a world, the episode printed as CSV (the domain's Domain::step).
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/cli/subcommands.h"
#include "physics/registry.h"

namespace cli {

namespace {

struct StepCommandOptions {
  std::string world;
  std::string domain;  // "" = guess from the world file
  std::string plant;
  std::string start;
  std::string actions = "-";
};

std::vector<double> parse_numbers(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::runtime_error(what + ": expected comma-separated numbers, got \"" + text + "\"");
    }
  }
  return out;
}

// The actions of `path` ("-" = stdin), one a line, into `s` with the line
// of each (for errors).
void read_actions(const std::string& path, physics::StepOptions& s) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) throw std::runtime_error(path + ": cannot open the actions file");
    in = &file;
  }
  const std::string name = path == "-" ? "<stdin>" : path;
  s.actions_name = name;
  std::string line;
  for (int n = 1; std::getline(*in, line); ++n) {
    auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    auto last = line.find_last_not_of(" \t\r");
    std::string tok = line.substr(first, last - first + 1);
    try {
      size_t used = 0;
      int a = std::stoi(tok, &used);
      if (used != tok.size()) throw std::invalid_argument(tok);
      s.actions.push_back(a);
      s.action_lines.push_back(n);
    } catch (const std::exception&) {
      throw std::runtime_error(name + ":" + std::to_string(n) +
                               ": expected one integer action a line, got \"" + tok + "\"");
    }
  }
}

int step_command(const StepCommandOptions& o) {
  const physics::Domain& d = domain_for(o.world, o.domain);
  physics::StepOptions s;
  s.world = o.world;
  s.plant = o.plant;
  s.start = parse_numbers(o.start, "--start");
  read_actions(o.actions, s);
  d.step(s, std::cout, std::cerr);
  return 0;
}

}  // namespace

Subcommand add_step(CLI::App& app) {
  auto options = std::make_shared<StepCommandOptions>();
  StepCommandOptions& o = *options;
  CLI::App* cmd = app.add_subcommand(
      "step", "Play atomic actions from a start on a world and print the episode as CSV");
  cmd->add_option("-w,--world", o.world, "World file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--domain", o.domain, "Domain (default: from the world file)");
  cmd->add_option("--plant", o.plant, "Plant (default: the domain's default)");
  cmd->add_option("--start", o.start, "Start values, comma-separated (domain-defined)")->required();
  cmd->add_option("--actions", o.actions, "Actions file, one integer a line, - = stdin")
      ->capture_default_str();
  return {cmd, [options](int&, char**&) { return step_command(*options); }};
}

}  // namespace cli

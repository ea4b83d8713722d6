// experiments/cli/cmd_world.cpp: `sbb world check FILE` (validate and
// summarise a world file) and `sbb world draw FILE -o OUT` (draw it).
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "experiments/cli/subcommands.h"
#include "physics/registry.h"

namespace cli {

namespace {

struct WorldOptions {
  std::string file;
  std::string domain;
  std::string out;
};

int world_check_command(const WorldOptions& o) {
  domain_for(o.file, o.domain).check_world(o.file, std::cout, std::cerr);
  return 0;
}

int world_draw_command(const WorldOptions& o) {
  domain_for(o.file, o.domain).draw_world(o.file, o.out, nullptr);
  std::cout << "wrote " << o.out << "\n";
  return 0;
}

}  // namespace

const physics::Domain& domain_for(const std::string& world, const std::string& domain) {
  return domain.empty() ? physics::domain_for_world(world) : physics::find_domain(domain);
}

std::vector<Subcommand> add_world(CLI::App& app) {
  auto options = std::make_shared<std::pair<WorldOptions, WorldOptions>>();
  WorldOptions& check = options->first;
  WorldOptions& draw = options->second;
  CLI::App* world_cmd = app.add_subcommand("world", "Check or draw a world file");
  world_cmd->require_subcommand(1);
  CLI::App* check_cmd =
      world_cmd->add_subcommand("check", "Validate a world file and summarise it");
  check_cmd->add_option("file", check.file, "World file")->required()->check(CLI::ExistingFile);
  check_cmd->add_option("--domain", check.domain, "Domain (default: from the world file)");
  CLI::App* draw_cmd = world_cmd->add_subcommand("draw", "Draw a world file to PNG or SVG");
  draw_cmd->add_option("file", draw.file, "World file")->required()->check(CLI::ExistingFile);
  draw_cmd->add_option("-o,--out", draw.out, "Output image, .png or .svg")->required();
  draw_cmd->add_option("--domain", draw.domain, "Domain (default: from the world file)");
  return {{check_cmd, [options](int&, char**&) { return world_check_command(options->first); }},
          {draw_cmd, [options](int&, char**&) { return world_draw_command(options->second); }}};
}

}  // namespace cli

// experiments/cli/run_setup.cpp: rebuilding a run from its run file.
#include "experiments/cli/run_setup.h"

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "base/fs.h"
#include "physics/registry.h"

namespace runfile {

namespace fs = std::filesystem;

namespace {

fs::path make_temp_dir() {
  try {
    return base::make_temp_folder("sbb-world-");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("the logged world: ") + e.what());
  }
}

}  // namespace

RunSetup::~RunSetup() {
  if (!world_dir.empty()) {
    std::error_code ec;
    fs::remove_all(world_dir, ec);
  }
}

std::string configured_plant(sbb::Config& config) {
  sbb::ConfigTable domain = config.root().table("domain");
  return domain.has("plant") ? domain.string("plant", "") : "";
}

namespace {

// The --world file of an override: it must exist and be a world of `domain`.
std::string checked_world(const std::string& given, const std::string& domain) {
  const fs::path path = fs::absolute(given).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw std::runtime_error("--world " + given + ": cannot find the world file (tried " +
                             path.string() + "); expected a " + domain + " world file");
  std::string found;
  for (const physics::Domain& d : physics::domains())
    if (found.empty() && d.recognizes(path)) found = std::string(d.name);
  if (found.empty())
    throw std::runtime_error("--world " + given + ": not a world file of any domain; expected a " +
                             domain + " world file");
  if (found != domain)
    throw std::runtime_error("--world " + given + ": a " + found + " world, but the run is of "
                             "domain " + domain + "; expected a " + domain + " world file");
  return path.string();
}

}  // namespace

std::unique_ptr<RunSetup> rebuild_run(const RunFile& file, const TaskOverride& override) {
  const RunInfo& info = file.info();
  auto s = std::make_unique<RunSetup>(
      sbb::Config::from_string(file.config_text(), file.path() + ":/config/toml"));
  // The logged world, under its own file name (domains may recognise worlds
  // by extension), unless another world replaces it.
  const std::string world = file.world_text();
  if (!override.world.empty()) {
    s->world_file = checked_world(override.world, info.domain);
    s->config.set("domain.world", base::toml_string(s->world_file), "--world " + override.world);
  } else if (!world.empty()) {
    s->world_dir = make_temp_dir();
    std::string name = fs::path(file.world_name()).filename().string();
    if (name.empty()) name = "world";
    s->world_file = (s->world_dir / name).string();
    std::ofstream out(s->world_file, std::ios::binary);
    out << world;
    out.close();
    if (!out) throw std::runtime_error("cannot write the logged world to " + s->world_file);
    s->config.set("domain.world=" + base::toml_string(s->world_file));
  }
  if (!override.plant.empty())
    s->config.set("domain.plant", base::toml_string(override.plant), "--plant " + override.plant);
  s->task = physics::make_task(s->config);
  s->rc = sbb::read_run_config(s->config, *s->task);
  s->plant = configured_plant(s->config);

  const sbb::Task& t = *s->task;
  if (override.world.empty() && t.world_text() != world)
    throw std::runtime_error(file.path() + ": the task made from the logged world does not hold "
                             "the logged world text");
  if (std::string(t.domain()) != info.domain || t.state_dim() != info.state_dim ||
      t.num_actions() != info.num_actions ||
      static_cast<int>(t.raw_state_names().size()) != info.raw_dim ||
      s->rc.params.registers != info.registers)
    throw std::runtime_error(file.path() + ": the task rebuilt from the logged configuration "
                             "does not match the file (domain " + info.domain + ", " +
                             std::to_string(info.state_dim) + " state variables, " +
                             std::to_string(info.num_actions) + " actions)");
  return s;
}

}  // namespace runfile

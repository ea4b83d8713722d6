// physics/registry.cpp: the registered task domains. A new domain is a new
// folder under physics/ and one line in the table below.
#include "physics/registry.h"

#include <stdexcept>

#include "physics/corridor/corridor_domain.h"
#include "physics/pinball/pinball_domain.h"
#include "physics/truck/truck_domain.h"

namespace physics {

void check_step_actions(const StepOptions& o, int n, const std::string& meanings) {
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

std::span<const Domain> domains() {
  static const Domain table[] = {
      pinball::domain(),
      truck::domain(),
      corridor::domain(),
  };
  return table;
}

const Domain& find_domain(std::string_view name) {
  std::string names;
  for (const Domain& d : domains()) {
    if (d.name == name) return d;
    names += (names.empty() ? "" : ", ") + std::string(d.name);
  }
  throw std::runtime_error("unknown domain \"" + std::string(name) + "\" (known: " + names + ")");
}

std::unique_ptr<sbb::Task> make_task(sbb::Config& cfg) {
  sbb::ConfigTable dom = cfg.root().table("domain");
  std::string names;
  for (const Domain& d : domains()) names += (names.empty() ? "\"" : ", \"") + std::string(d.name) + "\"";
  const std::string name = dom.string("name", "");
  if (name.empty()) dom.fail("name", "expected the domain's name, one of " + names);
  for (const Domain& d : domains()) {
    if (d.name != name) continue;
    std::unique_ptr<sbb::Task> task = d.make_task(dom, cfg);
    dom.finish();
    return task;
  }
  dom.fail("name", "unknown domain \"" + name + "\", expected one of " + names);
}

const Domain& domain_for_world(const std::filesystem::path& world) {
  for (const Domain& d : domains())
    if (d.recognizes(world)) return d;
  throw std::runtime_error(world.string() +
                           ": not a world file of any known domain (pinball mazes end in "
                           ".maze or .cfg, truck worlds in .truck)");
}

}  // namespace physics

// physics/registry.cpp: the registered task domains. A new domain is a new
// folder under physics/ and one line in the table below.
#include "physics/registry.h"

#include <stdexcept>

#include "physics/corridor/corridor_domain.h"
#include "physics/pinball/pinball_domain.h"
#include "physics/truck/truck_domain.h"

namespace physics {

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

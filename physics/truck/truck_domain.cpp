// physics/truck/truck_domain.cpp: PLACEHOLDER registry entry until the truck domain
// lands; every function reports that the domain is not built yet.
#include "physics/truck/truck_domain.h"

#include <stdexcept>

namespace truck {
namespace {
bool recognizes(const std::filesystem::path&) { return false; }
std::unique_ptr<sbb::Task> make_task(sbb::ConfigTable&, const sbb::Config&) {
  throw std::runtime_error("the truck domain is not implemented yet");
}
void check_world(const std::filesystem::path&, std::ostream&, std::ostream&) {
  throw std::runtime_error("the truck domain is not implemented yet");
}
void draw_world(const std::filesystem::path&, const std::filesystem::path&,
                const physics::Trajectory*) {
  throw std::runtime_error("the truck domain is not implemented yet");
}
void step(const physics::StepOptions&, std::ostream&, std::ostream&) {
  throw std::runtime_error("the truck domain is not implemented yet");
}
}  // namespace

physics::Domain domain() {
  return {"truck", "(not implemented yet)", recognizes, make_task, check_world, draw_world, step};
}

}  // namespace truck

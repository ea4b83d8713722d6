// fuzz/step_fuzz.cpp: `sbb step`'s inputs as the domains receive them: the
// --start values and the action stream, played on a shipped world by either
// domain and plant. Input: the first byte picks the world and plant, the
// first line after it holds the comma-separated start values (std::strtod),
// each further line one action (std::strtol). The CLI's own text parsing
// (experiments/cli/main.cpp) is not linked here.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "fuzz/fuzz_support.h"
#include "physics/registry.h"

namespace {

struct Target {
  const char* domain;
  const char* world;  // under data/worlds/
  const char* plant;
};
constexpr Target kTargets[] = {
    {"pinball", "pinball_simple.maze", "reference"}, {"pinball", "pinball_simple.maze", "box2d"},
    {"pinball", "pinball_hard.maze", "reference"},   {"pinball", "pinball_hard.maze", "box2d"},
    {"truck", "thesis.truck", "kinematic"},          {"truck", "thesis.truck", "dynamic"},
    {"truck", "two_walls.truck", "kinematic"},       {"truck", "two_walls.truck", "dynamic"},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const Target& t = kTargets[data[0] % (sizeof kTargets / sizeof kTargets[0])];
  std::string text(fuzz::as_text(data + 1, size - 1));
  const size_t eol = text.find('\n');
  const std::string start = text.substr(0, eol);
  std::istringstream stream(eol == std::string::npos ? std::string() : text.substr(eol + 1));

  physics::StepOptions o;
  o.world = std::string(SBB_SOURCE_DIR) + "/data/worlds/" + t.world;
  o.plant = t.plant;
  std::ostringstream out, err;
  try {
    std::istringstream items(start);
    for (std::string item; std::getline(items, item, ',');)
      o.start.push_back(std::strtod(item.c_str(), nullptr));
    for (std::string line; std::getline(stream, line);)
      o.actions.push_back(static_cast<int>(std::strtol(line.c_str(), nullptr, 10)));
    physics::find_domain(t.domain).step(o, out, err);
  } catch (const std::runtime_error&) {
    return 0;  // what main() reports as "error: ..." (exit 2)
  }
  // Accepted inputs print states, and states are finite numbers.
  const std::string csv = out.str();
  for (const char* bad : {"nan", "inf"})
    if (csv.find(bad) != std::string::npos) {
      std::fprintf(stderr, "sbb step printed %s:\n%s\n", bad, csv.c_str());
      std::abort();
    }
  return 0;
}

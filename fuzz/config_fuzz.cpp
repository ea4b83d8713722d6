// fuzz/config_fuzz.cpp: an experiment configuration through the whole
// validation `sbb run` makes (TOML syntax, --set overrides, the domain's
// task, the learner's keys, unknown keys), then the round trip a run file
// depends on: the effective configuration must read again without error.
// Input: TOML text; each line "#set KEY=VALUE" (a comment to TOML) is also
// applied as `--set KEY=VALUE`, in order. Relative world paths resolve
// against the working folder (run from the repository's root).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "physics/registry.h"
#include "base/config.h"
#include "sbb/run.h"
#include "worlds/world_error.h"

namespace {

// What `sbb run` does before it creates the run file (load_experiment in
// experiments/cli/main.cpp). Returns the effective configuration.
std::string validate(sbb::Config cfg) {
  std::unique_ptr<sbb::Task> task = physics::make_task(cfg);
  sbb::RunConfig rc = sbb::read_run_config(cfg, *task, -1);
  cfg.root().finish();
  (void)sbb::expand_run_pattern(rc.out, rc.name, rc.seed);
  return cfg.to_toml();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(fuzz::as_text(data, size));
  std::vector<std::string> sets;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("#set ", 0) == 0) sets.push_back(line.substr(5));

  std::string effective;
  try {
    sbb::Config cfg = sbb::Config::from_string(text, "fuzz.toml");
    for (const std::string& s : sets) cfg.set(s);
    effective = validate(std::move(cfg));
  } catch (const std::runtime_error&) {
    return 0;  // sbb::ConfigError, worlds::WorldError, ...: a clear error
  }
  // A valid configuration's effective form is what the run file stores and
  // what --resume, evaluate and replay read back: it must validate again.
  try {
    (void)validate(sbb::Config::from_string(effective, "effective.toml"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "the effective configuration does not read again: %s\n%s\n", e.what(),
                 effective.c_str());
    std::abort();
  }
  return 0;
}

// experiments/cli/run_setup.h: a run rebuilt from its run file alone:
// the logged effective configuration, the task made on the logged world
// (written to a temporary file, since domains load worlds from files), and
// the learner's configuration. What `sbb run --resume`, `sbb evaluate` and
// `sbb replay` start from, so that none of them depends on the original
// configuration or world file still existing unchanged.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "runfile/run_file.h"
#include "base/config.h"
#include "sbb/environment.h"
#include "sbb/run.h"

namespace runfile {

// What `sbb evaluate --plant NAME --world FILE` changes in a rebuilt run
// (transfer between plants and worlds): applied to the logged configuration
// as `--set domain.plant=NAME` and `--set domain.world=FILE` would be, so
// every rule of the domain's configuration applies. "" keeps the run's own.
struct TaskOverride {
  std::string plant;  // a plant of the run's domain
  std::string world;  // a world file of the run's domain
  bool empty() const { return plant.empty() && world.empty(); }
};

struct RunSetup {
  explicit RunSetup(sbb::Config c) : config(std::move(c)) {}
  ~RunSetup();  // removes the temporary world folder
  RunSetup(const RunSetup&) = delete;
  RunSetup& operator=(const RunSetup&) = delete;

  sbb::Config config;               // the logged configuration, [domain].world pointing at world_file
  std::unique_ptr<sbb::Task> task;  // made by the registered domain from [domain]
  sbb::RunConfig rc;                // read_run_config(config, *task)
  std::string world_file;           // the logged world's copy ("" if the run has no world file),
                                    // or the --world file of a TaskOverride
  std::filesystem::path world_dir;  // the copy's temporary folder ("" for none)
  std::string plant;                // [domain] plant of the task made ("" if the domain has none)
};

// Rebuilds the run of `file`. Throws std::runtime_error (or sbb::ConfigError)
// if the domain is unknown to this build, the configuration no longer reads,
// or the task made from the logged world does not match the file (another
// world text, state size or action count).
//
// With an override, the task is made under the other plant and/or on the
// other world instead; the checks against the file then skip the world
// text. Errors (ConfigError or std::runtime_error) name the option and what
// was expected: a plant the domain does not have, a world file that does
// not exist or belongs to another domain.
std::unique_ptr<RunSetup> rebuild_run(const RunFile& file, const TaskOverride& override = {});

// [domain] plant of a configuration ("" if it names none).
std::string configured_plant(sbb::Config& config);

}  // namespace runfile

// experiments/runfile/run_setup.h: a run rebuilt from its run file alone:
// the logged effective configuration, the task made on the logged world
// (written to a temporary file, since domains load worlds from files), and
// the learner's configuration. What `sbb run --resume`, `sbb evaluate` and
// `sbb replay` start from, so that none of them depends on the original
// configuration or world file still existing unchanged.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "experiments/runfile/run_file.h"
#include "sbb/config.h"
#include "sbb/environment.h"
#include "sbb/run.h"

namespace runfile {

struct RunSetup {
  explicit RunSetup(sbb::Config c) : config(std::move(c)) {}
  ~RunSetup();  // removes the temporary world folder
  RunSetup(const RunSetup&) = delete;
  RunSetup& operator=(const RunSetup&) = delete;

  sbb::Config config;               // the logged configuration, [domain].world pointing at world_file
  std::unique_ptr<sbb::Task> task;  // made by the registered domain from [domain]
  sbb::RunConfig rc;                // read_run_config(config, *task)
  std::string world_file;           // the logged world's copy ("" if the run has no world file)
  std::filesystem::path world_dir;  // its temporary folder
};

// Rebuilds the run of `file`. Throws std::runtime_error (or sbb::ConfigError)
// if the domain is unknown to this build, the configuration no longer reads,
// or the task made from the logged world does not match the file (another
// world text, state size or action count).
std::unique_ptr<RunSetup> rebuild_run(const RunFile& file);

}  // namespace runfile

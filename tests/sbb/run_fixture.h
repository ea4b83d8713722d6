// tests/sbb/run_fixture.h: the small corridor experiment that run_test.cpp
// and run_config_test.cpp both build: Table 4.2 in miniature (kBase), one
// phase or two levels, and the task with its read RunConfig.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/config.h"
#include "physics/corridor/corridor_domain.h"
#include "sbb/run_config.h"

namespace sbb::run_fixture {

inline const char* kBase = R"(
[run]
seed = 7
threads = 1
[sbb]
psize = 20
pgap = 5
hsize = 20
hgap = 10
omega = 6
[evaluation]
validation = 60
test = 60
)";

struct Experiment {
  std::unique_ptr<Task> task = corridor::make_corridor_task({});
  Config cfg;
  RunConfig rc;
  Experiment(const std::string& phases, std::vector<std::string> sets = {})
      : cfg(Config::from_string(std::string(kBase) + phases, "test.toml")) {
    for (auto& s : sets) cfg.set(s);
    rc = read_run_config(cfg, *task);
  }
};

inline const char* kOnePhase = R"(
[[phase]]
level = "new"
generations = 4
points = "start"
)";

inline const char* kTwoLevels = R"(
[[phase]]
level = "new"
generations = 3
points = "start_goal"
[[phase]]
level = "new"
generations = 3
points = "start"
)";

}  // namespace sbb::run_fixture

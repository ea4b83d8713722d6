// experiments/cli/cmd_domains.cpp: `sbb domains`: the registered task
// domains, one a line.
#include <iostream>

#include "experiments/cli/subcommands.h"
#include "physics/registry.h"

namespace cli {

Subcommand add_domains(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("domains", "List the registered task domains");
  return {cmd, [](int&, char**&) {
            for (const physics::Domain& d : physics::domains())
              std::cout << d.name << "\t" << d.summary << "\n";
            return 0;
          }};
}

}  // namespace cli

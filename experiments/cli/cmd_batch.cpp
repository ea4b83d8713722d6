// experiments/cli/cmd_batch.cpp: `sbb batch`: its options are
// experiments/batch/command.h's, and it runs under mpirun or alone
// (experiments/mpi/batch_transport.h).
#include <memory>

#include "experiments/batch/command.h"
#include "experiments/cli/subcommands.h"
#include "experiments/mpi/batch_transport.h"

namespace cli {

Subcommand add_batch(CLI::App& app) {
  auto options = std::make_shared<batch::BatchCli>();
  CLI::App* cmd = batch::add_subcommand(app, *options);
  return {cmd, [options](int& argc, char**& argv) {
            return mpi::batch_subcommand(*options, argc, argv);
          }};
}

}  // namespace cli

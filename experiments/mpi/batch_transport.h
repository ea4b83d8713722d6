// experiments/mpi/batch_transport.h: batch::Transport over MPI point-to-point
// messages (the tag is the message kind, the data a string), and
// batch_subcommand(), `sbb batch` under mpirun or alone.
#pragma once

#include <optional>
#include <string>

#include "experiments/batch/command.h"
#include "experiments/batch/transport.h"
#include "experiments/mpi/session.h"

namespace mpi {

class BatchTransport final : public batch::Transport {
 public:
  explicit BatchTransport(const Session& s) : session_(s) {}
  int rank() const override { return session_.rank(); }
  int size() const override { return session_.size(); }
  void send(int to, batch::Tag tag, const std::string& data) override;
  std::optional<batch::Message> receive() override;

 private:
  const Session& session_;
};

// `sbb batch`: with MPI if an MPI launcher started the program (rank 0
// coordinates, the others run trials), else in this process's children.
int batch_subcommand(batch::BatchCli& cli, int argc, char** argv);

}  // namespace mpi

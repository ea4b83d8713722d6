// experiments/mpi/batch_transport.cpp: the batch's messages over MPI.
#include "experiments/mpi/batch_transport.h"

#include <vector>

namespace mpi {

void BatchTransport::send(int to, batch::Tag tag, const std::string& data) {
  check(MPI_Send(data.data(), static_cast<int>(data.size()), MPI_CHAR, to, static_cast<int>(tag),
                 session_.comm()),
        "sending to rank " + std::to_string(to));
}

std::optional<batch::Message> BatchTransport::receive() {
  int flag = 0;
  MPI_Status st;
  check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, session_.comm(), &flag, &st), "waiting for a rank");
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  std::vector<char> buf(static_cast<size_t>(count));
  check(MPI_Recv(buf.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, session_.comm(),
                 MPI_STATUS_IGNORE),
        "receiving from rank " + std::to_string(st.MPI_SOURCE));
  batch::Message m;
  m.from = st.MPI_SOURCE;
  m.tag = static_cast<batch::Tag>(st.MPI_TAG);
  m.data.assign(buf.begin(), buf.end());
  return m;
}

int batch_subcommand(batch::BatchCli& cli, int argc, char** argv) {
  Session session(&argc, &argv);
  if (!session.active()) return batch::run_subcommand(cli, argc, argv, nullptr);
  BatchTransport transport(session);
  return batch::run_subcommand(cli, argc, argv, &transport);
}

}  // namespace mpi

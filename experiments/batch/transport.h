// experiments/batch/transport.h: how the processes of a batch spread over MPI
// ranks talk, seen from the batch: numbered processes exchanging small text
// messages. The batch knows nothing of MPI; experiments/mpi/ implements this
// over MPI (mpi::BatchTransport). A batch without a transport is one process.
#pragma once

#include <optional>
#include <string>

namespace batch {

// Message kinds (MPI tags in the MPI implementation).
enum class Tag : int {
  ready = 1,     // worker -> 0: "I can run this many more trials" (data: the number)
  assign = 2,    // 0 -> worker: run this trial (data: JSON job)
  progress = 3,  // worker -> 0: a running trial's phase and generation (JSON)
  result = 4,    // worker -> 0: a trial ended (JSON); its slot is free again
  stop = 5,      // 0 -> worker: interrupt your trials (they checkpoint), report them
  finish = 6,    // 0 -> worker: nothing more to do, exit
};

struct Message {
  int from = -1;
  Tag tag = Tag::ready;
  std::string data;
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual int rank() const = 0;  // this process, 0 = the coordinator
  virtual int size() const = 0;  // processes in the batch
  // Sends `data` to process `to` (returns once the data is buffered or sent).
  virtual void send(int to, Tag tag, const std::string& data) = 0;
  // A message that has arrived, if any (does not wait).
  virtual std::optional<Message> receive() = 0;
};

}  // namespace batch

// experiments/batch/batch.cpp: the entry points of `sbb batch`: the batch
// (its coordinator: coordinator.h), the ranks' worker loop and --status. What
// a trial's run file holds is trial_check.h's; trials as child processes,
// local_runner.h's.
#include "experiments/batch/batch.h"

#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "experiments/batch/coordinator.h"
#include "experiments/batch/local_runner.h"

namespace batch {

using nlohmann::json;

int default_jobs() {
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

int batch_command(const BatchOptions& options, Transport* transport, std::ostream& out,
                  std::ostream& err) {
  try {
    return coordinate(options, transport && transport->size() > 1 ? transport : nullptr, out, err);
  } catch (...) {
    // Rank 0 refused or failed: release the other ranks.
    if (transport)
      for (int r = 1; r < transport->size(); ++r) transport->send(r, Tag::finish, "");
    throw;
  }
}

int batch_worker(Transport& t, int jobs, std::ostream& err) {
  if (jobs <= 0) jobs = default_jobs();
  LocalRunner local(where_label(&t));
  t.send(0, Tag::ready, std::to_string(jobs));
  catch_stop_signals();
  bool finish = false, interrupted = false;
  while (!finish || local.running() > 0) {
    if (stop_requested() && !interrupted) {
      interrupted = true;
      local.interrupt_all();
    }
    for (std::optional<Message> m; (m = t.receive());) {
      if (m->tag == Tag::assign) {
        Job j = job_from_json(json::parse(m->data));
        try {
          local.start(j);
        } catch (const std::exception& e) {
          JobEnd end;
          end.id = j.id;
          end.reason = e.what();
          end.where = where_label(&t);
          t.send(0, Tag::result, to_json(end).dump());
        }
      } else if (m->tag == Tag::stop) {
        interrupted = true;
        local.interrupt_all();
      } else if (m->tag == Tag::finish) {
        finish = true;
      }
    }
    for (const Event& ev : local.poll(100)) {
      if (ev.ended) t.send(0, Tag::result, to_json(ev.end).dump());
      else
        t.send(0, Tag::progress,
               json{{"id", ev.id}, {"phase", ev.phase}, {"generation", ev.generation}}.dump());
    }
  }
  (void)err;
  restore_signals();
  return 0;
}

int status_command(const std::string& dir, bool json_out, std::ostream& out) {
  Manifest m = read_manifest(dir);
  if (json_out) print_status_json(m, out);
  else print_status(m, out);
  return 0;
}

}  // namespace batch

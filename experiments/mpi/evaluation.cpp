// experiments/mpi/evaluation.cpp: the distributed evaluation of one trial's
// training jobs: rank 0's backend, the other ranks' mirror of the run, and
// the byte-level messages between them.
#include "experiments/mpi/evaluation.h"

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>

namespace mpi {

namespace {

enum : uint8_t { kGeneration = 1, kEnd = 2 };
constexpr int kResultTag = 41;
constexpr int kSyncTag = 42;

// --- bytes ----------------------------------------------------------------------

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void put_size(size_t n) { put(static_cast<uint64_t>(n)); }
  std::vector<char>& bytes() { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& b) : b_(b) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at_ + sizeof(T) > b_.size()) throw std::runtime_error("MPI message from rank 0 is truncated");
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  size_t get_size() { return static_cast<size_t>(get<uint64_t>()); }

 private:
  const std::vector<char>& b_;
  size_t at_ = 0;
};

void put_program(Writer& w, const sbb::Program& p) {
  w.put_size(p.code.size());
  for (const sbb::Instruction& i : p.code) w.put(i);
}
sbb::Program get_program(Reader& r, const sbb::ProgramShape& shape) {
  sbb::Program p;
  p.code.resize(r.get_size());
  for (sbb::Instruction& i : p.code) i = r.get<sbb::Instruction>();
  sbb::compile(p, shape);  // the effective code, as rank 0 compiled it
  return p;
}
void put_symbiont(Writer& w, const sbb::Symbiont& s) {
  w.put(s.id);
  w.put(s.action);
  w.put(s.created);
  put_program(w, s.program);
}
sbb::Symbiont get_symbiont(Reader& r, const sbb::ProgramShape& shape) {
  sbb::Symbiont s;
  s.id = r.get<int64_t>();
  s.action = r.get<int32_t>();
  s.created = r.get<int64_t>();
  s.program = get_program(r, shape);
  return s;
}
void put_host(Writer& w, const sbb::Host& h) {
  w.put(h.id);
  w.put_size(h.members.size());
  for (int64_t m : h.members) w.put(m);
}
sbb::Host get_host(Reader& r) {
  sbb::Host h;
  h.id = r.get<int64_t>();
  h.members.resize(r.get_size());
  for (int64_t& m : h.members) m = r.get<int64_t>();
  return h;
}
void put_level(Writer& w, const sbb::Level& l) {
  w.put_size(l.symbionts.size());
  for (const sbb::Symbiont& s : l.symbionts) put_symbiont(w, s);
  w.put_size(l.hosts.size());
  for (const sbb::Host& h : l.hosts) put_host(w, h);
}
sbb::Level get_level(Reader& r, const sbb::ProgramShape& shape) {
  sbb::Level l;
  l.symbionts.resize(r.get_size());
  for (sbb::Symbiont& s : l.symbionts) s = get_symbiont(r, shape);
  l.hosts.resize(r.get_size());
  for (sbb::Host& h : l.hosts) h = get_host(r);
  return l;
}

// A frozen level's identity (its hosts, their members, its symbionts' ids).
uint64_t signature(const sbb::Level& l) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](int64_t v) { h = (h ^ static_cast<uint64_t>(v)) * 1099511628211ull; };
  for (const sbb::Symbiont& s : l.symbionts) mix(s.id);
  for (const sbb::Host& host : l.hosts) {
    mix(host.id);
    for (int64_t m : host.members) mix(m);
  }
  return h;
}

// Rank 0 sends `bytes` to every other rank, waiting at most `timeout`
// seconds (and not past `*stop`) for the sends to complete: point-to-point,
// not MPI_Bcast, since a collective with a dead rank never returns. Returns
// the rank that did not take its message, or 0.
int send_to_all(const Session& s, const std::vector<char>& bytes, double timeout,
                const std::atomic<bool>* stop) {
  std::vector<MPI_Request> req(static_cast<size_t>(s.size() - 1));
  for (int r = 1; r < s.size(); ++r)
    check(MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, r, kSyncTag, s.comm(),
                    &req[static_cast<size_t>(r - 1)]),
          "sending a generation to rank " + std::to_string(r));
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    int done = 0;
    check(MPI_Testall(static_cast<int>(req.size()), req.data(), &done, MPI_STATUSES_IGNORE),
          "sending a generation");
    if (done) return 0;
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (waited > timeout || (stop && stop->load())) {
      for (size_t i = 0; i < req.size(); ++i) {
        int flag = 0;
        MPI_Test(&req[i], &flag, MPI_STATUS_IGNORE);
        if (!flag) return static_cast<int>(i) + 1;
      }
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

// Ranks > 0: the next message from rank 0.
std::vector<char> receive_from_root(const Session& s) {
  MPI_Status st;
  check(MPI_Probe(0, kSyncTag, s.comm(), &st), "waiting for rank 0");
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  std::vector<char> bytes(static_cast<size_t>(count));
  check(MPI_Recv(bytes.data(), count, MPI_CHAR, 0, kSyncTag, s.comm(), MPI_STATUS_IGNORE),
        "receiving from rank 0");
  return bytes;
}

void put_outcome(Writer& w, const sbb::Outcome& o) {
  w.put(o.G);
  w.put(static_cast<uint8_t>(o.solved));
  w.put(o.steps);
  w.put(o.raw_return);
  w.put(o.reason);
}
sbb::Outcome get_outcome(Reader& r) {
  sbb::Outcome o;
  o.G = r.get<double>();
  o.solved = r.get<uint8_t>() != 0;
  o.steps = r.get<int32_t>();
  o.raw_return = r.get<double>();
  o.reason = r.get<int32_t>();
  return o;
}

void send_end(const Session& s) {
  std::vector<char> end{static_cast<char>(kEnd)};
  send_to_all(s, end, 10.0, nullptr);
}

}  // namespace

// --- rank 0 --------------------------------------------------------------------------

// A rank failed: say so now (the program ends with MPI_Abort, which kills
// every rank before an error could be printed the usual way), then throw.
std::string error_text(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(code, text, &len);
  return std::string(text, static_cast<size_t>(len));
}

[[noreturn]] void rank_failed(bool& broken, const std::string& what) {
  broken = true;
  std::cerr << "sbb: error: " << what << std::endl;
  throw std::runtime_error(what);
}

DistributedEvaluation::DistributedEvaluation(const Session& session, sbb::ProgramShape shape,
                                             const std::atomic<bool>* stop)
    : session_(session), shape_(shape), stop_(stop) {
  if (const char* t = std::getenv("SBB_MPI_RANK_TIMEOUT")) rank_timeout_ = std::atof(t);
}

DistributedEvaluation::~DistributedEvaluation() {
  if (broken_) return;
  try {
    send_end(session_);
  } catch (const std::exception&) {
  }
}

void DistributedEvaluation::run_training_jobs(const sbb::RunState& state,
                                              const sbb::PolicyGraph& graph, int level,
                                              std::vector<sbb::TrainingJob>& jobs, sbb::Mode mode,
                                              sbb::EpisodePool& pool, bool record,
                                              int64_t& episodes, int64_t& steps) {
  const int ranks = session_.size();
  if (record || ranks == 1 || jobs.empty()) {
    // Recorded generations (traces for the log) stay on rank 0.
    sbb::run_training_jobs(graph, level, jobs, mode, pool, record, episodes, steps);
    return;
  }
  // 1. Who plays what: longest jobs first, each to the least loaded rank.
  std::vector<int> order(jobs.size()), owner(jobs.size());
  for (size_t i = 0; i < jobs.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return jobs[a].points.size() > jobs[b].points.size();
  });
  std::vector<size_t> load(static_cast<size_t>(ranks), 0);
  for (int j : order) {
    const size_t r = static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    owner[static_cast<size_t>(j)] = static_cast<int>(r);
    load[r] += jobs[static_cast<size_t>(j)].points.size();
  }

  // 2. What the other ranks lack.
  Writer w;
  w.put(kGeneration);
  w.put(static_cast<int32_t>(level));
  w.put(static_cast<int32_t>(mode.points));
  w.put(static_cast<int32_t>(mode.reward));
  size_t keep = 0;
  while (keep < frozen_signature_.size() && keep < state.frozen.size() &&
         frozen_signature_[keep] == signature(state.frozen[keep]))
    ++keep;
  frozen_signature_.resize(keep);
  w.put_size(keep);
  w.put_size(state.frozen.size() - keep);
  for (size_t i = keep; i < state.frozen.size(); ++i) {
    put_level(w, state.frozen[i]);
    frozen_signature_.push_back(signature(state.frozen[i]));
  }
  const sbb::Level& cur = state.current;
  w.put_size(cur.hosts.size());
  for (const sbb::Host& h : cur.hosts) w.put(h.id);
  std::set<int64_t> hosts_now, symbionts_now;
  std::vector<const sbb::Host*> new_hosts;
  for (const sbb::Host& h : cur.hosts) {
    hosts_now.insert(h.id);
    if (!hosts_.count(h.id)) new_hosts.push_back(&h);
    symbionts_now.insert(h.members.begin(), h.members.end());
  }
  w.put_size(new_hosts.size());
  for (const sbb::Host* h : new_hosts) put_host(w, *h);
  std::vector<const sbb::Symbiont*> new_symbionts;
  for (const sbb::Symbiont& s : cur.symbionts)
    if (symbionts_now.count(s.id) && !symbionts_.count(s.id)) new_symbionts.push_back(&s);
  w.put_size(new_symbionts.size());
  for (const sbb::Symbiont* s : new_symbionts) put_symbiont(w, *s);
  hosts_ = std::move(hosts_now);
  symbionts_ = std::move(symbionts_now);
  w.put_size(state.points.size());
  std::set<int64_t> points_now;
  std::vector<const sbb::Point*> new_points;
  for (const sbb::Point& p : state.points) {
    w.put(p.id);
    points_now.insert(p.id);
    if (!points_.count(p.id)) new_points.push_back(&p);
  }
  w.put_size(new_points.size());
  for (const sbb::Point* p : new_points) w.put(*p);
  points_ = std::move(points_now);
  // The jobs.
  w.put_size(jobs.size());
  for (size_t j = 0; j < jobs.size(); ++j) {
    const sbb::TrainingJob& job = jobs[j];
    w.put(cur.hosts[static_cast<size_t>(job.host)].id);
    w.put(static_cast<int32_t>(owner[j]));
    w.put(job.context ? *job.context : sbb::HostContext{});
    w.put(static_cast<uint8_t>(job.context != nullptr));
    // A new host plays every point, in id order: say so in one byte
    // instead of 120 ids.
    bool all = job.points.size() == state.points.size();
    for (size_t k = 0; all && k < job.points.size(); ++k) all = job.points[k] == &state.points[k];
    w.put(static_cast<uint8_t>(all));
    if (all) continue;
    w.put_size(job.points.size());
    for (const sbb::Point* p : job.points) w.put(p->id);
  }
  bytes_sent_ += w.bytes().size();
  const double send_timeout = rank_timeout_ > 0 ? rank_timeout_ : 60.0;
  if (int r = send_to_all(session_, w.bytes(), send_timeout, stop_); r != 0) {
    rank_failed(broken_, "rank " + std::to_string(r) + " did not take generation " +
                             std::to_string(state.generation) +
                             "'s episodes: it died or hangs; the run file keeps its last "
                             "checkpoint, continue with sbb run --resume");
  }

  // 3. Rank 0's own share, on its threads.
  std::vector<sbb::TrainingJob> mine;
  std::vector<size_t> mine_index;
  for (size_t j = 0; j < jobs.size(); ++j)
    if (owner[j] == 0) {
      mine.push_back(jobs[j]);
      mine_index.push_back(j);
    }
  int64_t e = 0, s = 0;
  const auto share_start = std::chrono::steady_clock::now();
  sbb::run_training_jobs(graph, level, mine, mode, pool, false, e, s);
  const auto waiting_since = std::chrono::steady_clock::now();
  // A rank that does not answer within this is taken for dead: under
  // `mpirun --enable-recovery` (or a launcher that does not end the job
  // when a rank dies) nothing else would tell.
  const double own = std::chrono::duration<double>(waiting_since - share_start).count();
  const double timeout = rank_timeout_ > 0 ? rank_timeout_ : 60.0 + 20.0 * own;
  for (size_t k = 0; k < mine.size(); ++k) jobs[mine_index[k]].results = std::move(mine[k].results);

  // 4. The others' results, in job order per rank.
  for (int r = 1; r < ranks; ++r) {
    int flag = 0;
    MPI_Status st;
    for (;;) {
      const int code = MPI_Iprobe(r, kResultTag, session_.comm(), &flag, &st);
      if (code != MPI_SUCCESS)
        rank_failed(broken_, "rank " + std::to_string(r) + " failed during generation " +
                                 std::to_string(state.generation) + " (" + error_text(code) +
                                 "); the run file keeps its last checkpoint, continue with sbb run --resume");
      if (flag) break;
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - waiting_since).count();
      if (waited > timeout) {
        rank_failed(broken_,
            "rank " + std::to_string(r) + " has not answered for " + std::to_string(static_cast<int>(waited)) +
            " s in generation " + std::to_string(state.generation) +
            ": it died or hangs; the run file keeps its last checkpoint, continue with sbb run --resume");
      }
      if (stop_ && stop_->load()) {
        rank_failed(broken_, 
            "stopped while waiting for rank " + std::to_string(r) + " in generation " +
            std::to_string(state.generation) +
            " (a rank died or the job is ending); the run file keeps its last checkpoint, "
            "continue with sbb run --resume");
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    int count = 0;
    MPI_Get_count(&st, MPI_CHAR, &count);
    std::vector<char> buf(static_cast<size_t>(count));
    const int code = MPI_Recv(buf.data(), count, MPI_CHAR, r, kResultTag, session_.comm(), MPI_STATUS_IGNORE);
    if (code != MPI_SUCCESS)
      rank_failed(broken_, "receiving rank " + std::to_string(r) + "'s results: " + error_text(code));
    bytes_received_ += buf.size();
    Reader rd(buf);
    for (size_t j = 0; j < jobs.size(); ++j) {
      if (owner[j] != r) continue;
      sbb::TrainingJob& job = jobs[j];
      const sbb::HostContext ctx = rd.get<sbb::HostContext>();
      if (job.context) *job.context = ctx;
      job.results.resize(rd.get_size());
      if (job.results.size() != job.points.size())
        throw std::runtime_error("rank " + std::to_string(r) + " returned a job of the wrong size");
      for (sbb::Outcome& o : job.results) o = get_outcome(rd);
    }
  }
  for (const sbb::TrainingJob& job : jobs) {
    episodes += static_cast<int64_t>(job.results.size());
    for (const sbb::Outcome& o : job.results) steps += o.steps;
  }
  ++generations_;
}

// --- the other ranks -----------------------------------------------------------------

int serve_evaluation(const Session& session, const sbb::Task& task, const sbb::RunConfig& rc) {
  const sbb::ProgramShape shape{rc.params.registers, task.state_dim()};
  sbb::EpisodePool pool(task, sbb::resolve_threads(rc.threads));
  std::vector<sbb::Level> frozen;
  sbb::Level current;
  std::vector<sbb::Point> points;
  for (;;) {
    std::vector<char> bytes = receive_from_root(session);
    Reader r(bytes);
    if (r.get<uint8_t>() != kGeneration) return 0;
    const int level = r.get<int32_t>();
    sbb::Mode mode;
    mode.points = r.get<int32_t>();
    mode.reward = r.get<int32_t>();
    // The mirror: frozen levels, the current level, the points.
    frozen.resize(r.get_size());
    for (size_t n = r.get_size(); n > 0; --n) frozen.push_back(get_level(r, shape));
    std::set<int64_t> alive;
    for (size_t n = r.get_size(); n > 0; --n) alive.insert(r.get<int64_t>());
    std::erase_if(current.hosts, [&](const sbb::Host& h) { return !alive.count(h.id); });
    for (size_t n = r.get_size(); n > 0; --n) current.hosts.push_back(get_host(r));
    std::sort(current.hosts.begin(), current.hosts.end(),
              [](const sbb::Host& a, const sbb::Host& b) { return a.id < b.id; });
    for (size_t n = r.get_size(); n > 0; --n) current.symbionts.push_back(get_symbiont(r, shape));
    std::set<int64_t> used;
    for (const sbb::Host& h : current.hosts) used.insert(h.members.begin(), h.members.end());
    std::erase_if(current.symbionts, [&](const sbb::Symbiont& s) { return !used.count(s.id); });
    std::sort(current.symbionts.begin(), current.symbionts.end(),
              [](const sbb::Symbiont& a, const sbb::Symbiont& b) { return a.id < b.id; });
    std::set<int64_t> live_points;
    for (size_t n = r.get_size(); n > 0; --n) live_points.insert(r.get<int64_t>());
    std::erase_if(points, [&](const sbb::Point& p) { return !live_points.count(p.id); });
    for (size_t n = r.get_size(); n > 0; --n) points.push_back(r.get<sbb::Point>());
    std::sort(points.begin(), points.end(), [](const sbb::Point& a, const sbb::Point& b) { return a.id < b.id; });
    // This rank's jobs.
    std::vector<sbb::TrainingJob> jobs;
    std::vector<sbb::HostContext> contexts;
    const size_t njobs = r.get_size();
    contexts.reserve(njobs);
    for (size_t j = 0; j < njobs; ++j) {
      const int64_t host_id = r.get<int64_t>();
      const int owner = r.get<int32_t>();
      const sbb::HostContext ctx = r.get<sbb::HostContext>();
      const bool has_context = r.get<uint8_t>() != 0;
      const bool all = r.get<uint8_t>() != 0;
      std::vector<const sbb::Point*> pts;
      if (all)
        for (const sbb::Point& p : points) pts.push_back(&p);
      for (size_t n = all ? 0 : r.get_size(); n > 0; --n) {
        const int64_t id = r.get<int64_t>();
        auto it = std::lower_bound(points.begin(), points.end(), id,
                                   [](const sbb::Point& p, int64_t v) { return p.id < v; });
        if (it == points.end() || it->id != id) throw std::runtime_error("rank 0 named an unknown point");
        pts.push_back(&*it);
      }
      if (owner != session.rank()) continue;
      const int h = sbb::find_host(current, host_id);
      if (h < 0) throw std::runtime_error("rank 0 named an unknown host");
      contexts.push_back(ctx);
      sbb::TrainingJob job;
      job.host = h;
      job.points = std::move(pts);
      job.context = has_context ? &contexts.back() : nullptr;
      jobs.push_back(std::move(job));
    }
    sbb::PolicyGraph graph(frozen, current, shape);
    int64_t e = 0, s = 0;
    sbb::run_training_jobs(graph, level, jobs, mode, pool, false, e, s);
    Writer w;
    for (const sbb::TrainingJob& job : jobs) {
      w.put(job.context ? *job.context : sbb::HostContext{});
      w.put_size(job.results.size());
      for (const sbb::Outcome& o : job.results) put_outcome(w, o);
    }
    check(MPI_Send(w.bytes().data(), static_cast<int>(w.bytes().size()), MPI_CHAR, 0, kResultTag,
                   session.comm()),
          "sending results to rank 0");
  }
}

// --- sbb run's ranks ------------------------------------------------------------------

TrialRanks::TrialRanks(int* argc, char*** argv) : session_(argc, argv) {}

TrialRanks::~TrialRanks() {
  if (!session_.active() || session_.rank() != 0 || session_.size() == 1) return;
  if (backend_ && backend_->broken()) {
    // Another rank failed: MPI cannot finalise with it; end the job.
    MPI_Abort(session_.comm(), 2);
  }
  if (backend_) {
    if (!quiet_)
      std::cerr << "mpi: " << session_.size() << " ranks, " << backend_->generations()
              << " distributed generations, "
              << (backend_->generations() > 0 ? backend_->bytes_sent() / static_cast<uint64_t>(backend_->generations()) : 0)
              << " bytes sent to each rank and "
              << (backend_->generations() > 0 ? backend_->bytes_received() / static_cast<uint64_t>(backend_->generations()) : 0)
              << " bytes of results received per generation\n";
    backend_.reset();  // tells the other ranks to end
  } else {
    try {
      send_end(session_);  // rank 0 ended before evolving (an error, --dry-run)
    } catch (const std::exception&) {
    }
  }
}

int TrialRanks::serve(const sbb::Task& task, const sbb::RunConfig& rc) {
  return serve_evaluation(session_, task, rc);
}

sbb::EvaluationBackend* TrialRanks::backend(const sbb::Learner& learner,
                                            const std::atomic<bool>* stop, bool quiet) {
  if (!session_.active() || session_.size() == 1 || session_.rank() != 0) return nullptr;
  quiet_ = quiet;
  const sbb::ProgramShape shape{learner.config().params.registers, learner.task().state_dim()};
  backend_ = std::make_unique<DistributedEvaluation>(session_, shape, stop);
  return backend_.get();
}

}  // namespace mpi

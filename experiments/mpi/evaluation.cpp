// experiments/mpi/evaluation.cpp: the distributed evaluation of one trial's
// training jobs: rank 0's backend, the other ranks' mirror of the run, and
// the byte-level messages between them.
#include "experiments/mpi/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <deque>
#include <exception>
#include <iomanip>
#include <iostream>
#include <list>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>

#include <omp.h>

namespace mpi {

namespace {

enum : uint8_t { kGeneration = 1, kEnd = 2 };
constexpr int kResultTag = 41;  // rank > 0 to rank 0: results, and a request for more
constexpr int kSyncTag = 42;    // rank 0 to all: a generation (or the end)
constexpr int kGrantTag = 43;   // rank 0 to rank > 0: more jobs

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

// Rank 0's point-to-point messages in flight: each buffer lives until its
// send completes.
class Outbox {
 public:
  void send(std::vector<char> bytes, int rank, int tag, MPI_Comm comm) {
    sends_.push_back({std::move(bytes), MPI_REQUEST_NULL, rank});
    Send& s = sends_.back();
    check(MPI_Isend(s.bytes.data(), static_cast<int>(s.bytes.size()), MPI_CHAR, rank, tag, comm, &s.request),
          "sending jobs to rank " + std::to_string(rank));
  }
  // Forgets the completed sends.
  void progress() {
    std::erase_if(sends_, [](Send& s) {
      int done = 0;
      MPI_Test(&s.request, &done, MPI_STATUS_IGNORE);
      return done != 0;
    });
  }
  // Waits at most `timeout` seconds (and not past `*stop`) for every send;
  // returns the rank of one that did not complete, or 0.
  int drain(double timeout, const std::atomic<bool>* stop) {
    const auto start = std::chrono::steady_clock::now();
    for (progress(); !sends_.empty(); progress()) {
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (waited > timeout || (stop && stop->load())) return sends_.front().rank;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return 0;
  }

 private:
  struct Send {
    std::vector<char> bytes;
    MPI_Request request;
    int rank;
  };
  std::list<Send> sends_;  // stable addresses: MPI holds the request and buffer
};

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

// Jobs rank 0 hands a rank > 0: their indices, and whether there are more.
struct Grant {
  bool closed = false;  // rank 0 has no more this generation
  std::vector<int> jobs;
};
void put_grant(Writer& w, const Grant& g) {
  w.put(static_cast<uint8_t>(g.closed));
  w.put_size(g.jobs.size());
  for (int j : g.jobs) w.put(static_cast<int32_t>(j));
}
Grant read_grant(Reader& r, size_t jobs) {
  Grant g;
  g.closed = r.get<uint8_t>() != 0;
  g.jobs.resize(r.get_size());
  for (int& j : g.jobs) {
    j = r.get<int32_t>();
    if (j < 0 || static_cast<size_t>(j) >= jobs) throw std::runtime_error("rank 0 granted an unknown job");
  }
  return g;
}

// What a worker found when it looked for a job.
enum class Play { played, wait, none };  // none: no job will come this generation

// Runs a generation's jobs on `workers` threads beside a talker: the
// calling thread (the one that called MPI_Init, so the only one that talks
// MPI) runs `talk(idle)` until it returns false, idle meaning no worker
// was playing just before (a worker that has just taken a job may not count
// yet: a rank's own count of work in hand decides when it is done); workers call `play_one(w)` (w = 0 .. workers - 1, the pool
// slot) until it returns Play::none or the talker ends. The talker looks
// every 2 ms while workers play (a rank asks for more while it still holds
// a job per thread, so that is soon enough, and cheap beside the workers)
// and every 0.1 ms while none does (then nothing else wants the core).
// Should OpenMP give a single thread, the talker plays too, between talks.
// The first exception of either is rethrown here.
template <class PlayOne, class Talk>
void talk_while_playing(int workers, PlayOne&& play_one, Talk&& talk) {
  std::atomic<int> active{0};
  std::atomic<bool> over{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto fail = [&] {
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::current_exception();
    over = true;
  };
#pragma omp parallel num_threads(workers + 1)
  {
    const int t = omp_get_thread_num(), n = omp_get_num_threads();
    if (t == 0) {
      try {
        for (;;) {
          const bool played = n == 1 && play_one(0) == Play::played;
          if (over.load() || !talk(active.load() == 0)) break;
          if (!played)
            std::this_thread::sleep_for(std::chrono::microseconds(active.load() > 0 ? 2000 : 100));
        }
      } catch (...) {
        fail();
      }
      over = true;
    } else if (t <= workers) {
      try {
        for (Play p = Play::wait; p != Play::none && !over.load();) {
          ++active;
          p = over.load() ? Play::none : play_one(t - 1);
          --active;
          if (p == Play::wait) std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
      } catch (...) {
        --active;
        fail();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
}

// A rank > 0's part of one generation: the jobs granted and not yet played,
// the ones played and not yet returned, and the conversation with rank 0.
class Share {
 public:
  explicit Share(int threads) : threads_(threads) {}

  // Adds a grant to the queue.
  void take(const Grant& g) {
    std::lock_guard<std::mutex> lock(m_);
    closed_ = g.closed;
    asked_ = false;
    queue_.insert(queue_.end(), g.jobs.begin(), g.jobs.end());
  }

  // Plays the granted jobs on the pool's threads, asking for more while rank
  // 0 has any, and returns the results.
  void play(const Session& session, const sbb::PolicyGraph& graph, int level,
            std::vector<sbb::TrainingJob>& jobs, sbb::Mode mode, sbb::EpisodePool& pool) {
    auto play_one = [&](int w) {
      int j = -1;
      {
        std::lock_guard<std::mutex> lock(m_);
        if (queue_.empty()) return closed_ ? Play::none : Play::wait;
        j = queue_.front();
        queue_.pop_front();
        ++in_flight_;
      }
      const auto t0 = std::chrono::steady_clock::now();
      sbb::run_training_job(graph, level, jobs[static_cast<size_t>(j)], mode, pool.lanes(w), false);
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::lock_guard<std::mutex> lock(m_);
      played_.push_back(j);
      --in_flight_;
      busy_ += dt;
      return Play::played;
    };
    talk_while_playing(pool.threads(), play_one, [&](bool) { return talk(session, jobs); });
  }

 private:
  // Takes rank 0's grants and, while it has more, asks for more as soon as
  // no more than one job per thread waits, returning the jobs played so far
  // with the request. Once rank 0 has no more and every granted job is
  // played, returns the last results and false. (Counted under the queue's
  // lock: a worker that has just taken the last job is not yet "playing"
  // to the talker's `idle`.)
  bool talk(const Session& session, const std::vector<sbb::TrainingJob>& jobs) {
    for (;;) {
      int flag = 0;
      MPI_Status st;
      check(MPI_Iprobe(0, kGrantTag, session.comm(), &flag, &st), "waiting for jobs from rank 0");
      if (!flag) break;
      int count = 0;
      MPI_Get_count(&st, MPI_CHAR, &count);
      std::vector<char> bytes(static_cast<size_t>(count));
      check(MPI_Recv(bytes.data(), count, MPI_CHAR, 0, kGrantTag, session.comm(), MPI_STATUS_IGNORE),
            "receiving jobs from rank 0");
      Reader r(bytes);
      take(read_grant(r, jobs.size()));
    }
    Writer w;
    bool more = true;
    {
      std::lock_guard<std::mutex> lock(m_);
      int want = 0;
      if (!closed_ && !asked_ && queue_.size() <= static_cast<size_t>(threads_))
        want = 2 * threads_ - static_cast<int>(queue_.size());
      more = !(closed_ && queue_.empty() && in_flight_ == 0);
      if (want == 0 && (more || played_.empty())) return more;
      asked_ = want > 0;
      w.put(static_cast<int32_t>(threads_));
      w.put(busy_ / threads_);
      w.put(static_cast<int32_t>(want));
      w.put_size(played_.size());
      for (int j : played_) {
        const sbb::TrainingJob& job = jobs[static_cast<size_t>(j)];
        w.put(static_cast<int32_t>(j));
        w.put(job.context ? *job.context : sbb::HostContext{});
        w.put_size(job.results.size());
        for (const sbb::Outcome& o : job.results) put_outcome(w, o);
      }
      played_.clear();
      busy_ = 0;
    }
    check(MPI_Send(w.bytes().data(), static_cast<int>(w.bytes().size()), MPI_CHAR, 0, kResultTag,
                   session.comm()),
          "sending results to rank 0");
    return more;
  }

  std::mutex m_;
  int threads_;
  std::deque<int> queue_;    // granted, not yet played
  int in_flight_ = 0;        // taken from the queue, not yet played
  std::vector<int> played_;  // played, not yet returned
  bool closed_ = false;      // rank 0 has no more
  bool asked_ = false;       // a request is unanswered
  double busy_ = 0;          // thread-seconds of the played jobs
};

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
  const std::string text =
      what + "; the run file keeps its last checkpoint, continue with sbb run --resume";
  std::cerr << "sbb: error: " << text << std::endl;
  throw std::runtime_error(text);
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

namespace {

// Step 2 of a generation: what the other ranks lack of `state`. They hold
// the frozen levels of `frozen_signature`, the hosts, symbionts and points
// of the sets named; those are brought up to date.
void put_state_delta(Writer& w, const sbb::RunState& state,
                     std::vector<uint64_t>& frozen_signature, std::set<int64_t>& hosts,
                     std::set<int64_t>& symbionts, std::set<int64_t>& points) {
  size_t keep = 0;
  while (keep < frozen_signature.size() && keep < state.frozen.size() &&
         frozen_signature[keep] == signature(state.frozen[keep]))
    ++keep;
  frozen_signature.resize(keep);
  w.put_size(keep);
  w.put_size(state.frozen.size() - keep);
  for (size_t i = keep; i < state.frozen.size(); ++i) {
    put_level(w, state.frozen[i]);
    frozen_signature.push_back(signature(state.frozen[i]));
  }
  const sbb::Level& cur = state.current;
  w.put_size(cur.hosts.size());
  for (const sbb::Host& h : cur.hosts) w.put(h.id);
  std::set<int64_t> hosts_now, symbionts_now;
  std::vector<const sbb::Host*> new_hosts;
  for (const sbb::Host& h : cur.hosts) {
    hosts_now.insert(h.id);
    if (!hosts.count(h.id)) new_hosts.push_back(&h);
    symbionts_now.insert(h.members.begin(), h.members.end());
  }
  w.put_size(new_hosts.size());
  for (const sbb::Host* h : new_hosts) put_host(w, *h);
  std::vector<const sbb::Symbiont*> new_symbionts;
  for (const sbb::Symbiont& s : cur.symbionts)
    if (symbionts_now.count(s.id) && !symbionts.count(s.id)) new_symbionts.push_back(&s);
  w.put_size(new_symbionts.size());
  for (const sbb::Symbiont* s : new_symbionts) put_symbiont(w, *s);
  hosts = std::move(hosts_now);
  symbionts = std::move(symbionts_now);
  w.put_size(state.points.size());
  std::set<int64_t> points_now;
  std::vector<const sbb::Point*> new_points;
  for (const sbb::Point& p : state.points) {
    w.put(p.id);
    points_now.insert(p.id);
    if (!points.count(p.id)) new_points.push_back(&p);
  }
  w.put_size(new_points.size());
  for (const sbb::Point* p : new_points) w.put(*p);
  points = std::move(points_now);
}

// The jobs, in job order: each one's host, its context, and its points (a
// new host plays every point, in id order: said in one byte instead of 120
// ids).
void put_jobs(Writer& w, const sbb::RunState& state, const std::vector<sbb::TrainingJob>& jobs) {
  w.put_size(jobs.size());
  for (const sbb::TrainingJob& job : jobs) {
    w.put(state.current.hosts[static_cast<size_t>(job.host)].id);
    w.put(job.context ? *job.context : sbb::HostContext{});
    w.put(static_cast<uint8_t>(job.context != nullptr));
    bool all = job.points.size() == state.points.size();
    for (size_t k = 0; all && k < job.points.size(); ++k) all = job.points[k] == &state.points[k];
    w.put(static_cast<uint8_t>(all));
    if (all) continue;
    w.put_size(job.points.size());
    for (const sbb::Point* p : job.points) w.put(p->id);
  }
}

// Rank `r`'s played jobs from its message into `jobs` (their results and
// contexts); returns how many.
size_t read_played(Reader& rd, int r, std::vector<sbb::TrainingJob>& jobs) {
  const size_t n = rd.get_size();
  for (size_t k = 0; k < n; ++k) {
    const size_t j = static_cast<size_t>(rd.get<int32_t>());
    if (j >= jobs.size())
      throw std::runtime_error("rank " + std::to_string(r) + " returned an unknown job");
    sbb::TrainingJob& job = jobs[j];
    const sbb::HostContext ctx = rd.get<sbb::HostContext>();
    if (job.context) *job.context = ctx;
    job.results.resize(rd.get_size());
    if (job.results.size() != job.points.size())
      throw std::runtime_error("rank " + std::to_string(r) + " returned a job of the wrong size");
    for (sbb::Outcome& o : job.results) o = get_outcome(rd);
  }
  return n;
}

}  // namespace

// One generation's hand-out: the jobs in the order they are handed out
// (longest expected first, TrainingJob::expected_steps), taken from the
// front by rank 0's workers and in grants by the other ranks. A grant is at
// least `want` jobs (what the rank asked for: enough to keep its threads
// busy) and at least 1 / (2 x all threads) of the expected steps not yet
// handed out (guided self-scheduling: large grants while much is left, so
// few messages, single jobs at the end, so the ranks finish together).
// With it, what rank 0's talker keeps while the generation lasts: the
// grants on their way, and when each rank was last heard from.
struct DistributedEvaluation::HandOut {
  HandOut(const std::vector<sbb::TrainingJob>& j, const std::vector<int>& threads,
          std::chrono::steady_clock::time_point generation_start)
      : jobs(j), order(sbb::longest_first(j)), left(order.size() + 1, 0.0),
        outstanding(threads.size(), 0), closed(threads.size(), 0),
        last_heard(threads.size(), 0.0), start(generation_start) {
    for (size_t k = order.size(); k-- > 0;)
      left[k] = left[k + 1] + jobs[static_cast<size_t>(order[k])].expected_steps;
    for (int t : threads) all_threads += t;
  }
  // The next job to play; -1 when every job is handed out.
  int take() {
    const size_t k = next.fetch_add(1);
    return k < order.size() ? order[k] : -1;
  }
  bool all_taken() const { return next.load() >= order.size(); }
  void grant(Writer& out, int r, int want) {
    Grant g;
    const double target = left[std::min(next.load(), order.size())] / (2.0 * all_threads);
    double granted = 0;
    for (int j; (static_cast<int>(g.jobs.size()) < want || granted < target) && (j = take()) >= 0;) {
      g.jobs.push_back(j);
      granted += jobs[static_cast<size_t>(j)].expected_steps;
    }
    g.closed = all_taken();
    closed[static_cast<size_t>(r)] = g.closed;
    outstanding[static_cast<size_t>(r)] += static_cast<int>(g.jobs.size());
    put_grant(out, g);
  }
  // Seconds since the generation started.
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  // A rank with jobs granted and not returned, or not yet told there is no
  // more (0: none).
  int busy_rank() const {
    for (size_t r = 1; r < closed.size(); ++r)
      if (outstanding[r] > 0 || !closed[r]) return static_cast<int>(r);
    return 0;
  }

  const std::vector<sbb::TrainingJob>& jobs;
  const std::vector<int> order;
  std::atomic<size_t> next{0};
  std::vector<double> left;       // expected steps from position k on
  int all_threads = 0;
  std::vector<int> outstanding;   // per rank: jobs granted, not returned
  std::vector<uint8_t> closed;    // per rank: told there is no more
  Outbox outbox;                  // grants on their way
  std::vector<double> last_heard;  // per rank: seconds()
  const std::chrono::steady_clock::time_point start;
  double waiting_since = -1;  // seconds() when rank 0's own work was done (-1: not yet)
  double timeout = 0;         // for the other ranks from then, seconds
};

void DistributedEvaluation::send_generation(HandOut& hand_out, const sbb::RunState& state,
                                            int level, sbb::Mode mode,
                                            const std::vector<sbb::TrainingJob>& jobs) {
  Writer w;
  w.put(kGeneration);
  w.put(static_cast<int32_t>(level));
  w.put(static_cast<int32_t>(mode.points));
  w.put(static_cast<int32_t>(mode.reward));
  put_state_delta(w, state, frozen_signature_, hosts_, symbionts_, points_);
  put_jobs(w, state, jobs);
  // Each other rank's first grant, from the front of the hand-out order.
  for (int r = 1; r < session_.size(); ++r)
    hand_out.grant(w, r, 2 * threads_[static_cast<size_t>(r)]);
  bytes_sent_ += w.bytes().size();
  const double send_timeout = rank_timeout_ > 0 ? rank_timeout_ : 60.0;
  if (int r = send_to_all(session_, w.bytes(), send_timeout, stop_); r != 0) {
    rank_failed(broken_, "rank " + std::to_string(r) + " did not take generation " +
                             std::to_string(state.generation) +
                             "'s episodes: it died or hangs");
  }
}

// Rank 0's own work is done: true while another rank still plays; throws
// (rank_failed) if one has not answered within the timeout, counted from
// then, or the program is stopping.
bool DistributedEvaluation::others_still_playing(HandOut& h, int64_t generation) {
  if (h.waiting_since < 0) {
    h.waiting_since = h.seconds();
    h.timeout = rank_timeout_ > 0 ? rank_timeout_ : 60.0 + 20.0 * h.waiting_since;
  }
  const int busy_rank = h.busy_rank();
  if (busy_rank == 0) return false;
  const double waited =
      h.seconds() - std::max(h.waiting_since, h.last_heard[static_cast<size_t>(busy_rank)]);
  if (waited > h.timeout)
    rank_failed(broken_, "rank " + std::to_string(busy_rank) + " has not answered for " +
                             std::to_string(static_cast<int>(waited)) + " s in generation " +
                             std::to_string(generation) + ": it died or hangs");
  if (stop_ && stop_->load())
    rank_failed(broken_, "stopped while waiting for rank " + std::to_string(busy_rank) +
                             " in generation " + std::to_string(generation) +
                             " (a rank died or the job is ending)");
  return true;
}

// Takes every result message that has come, and grants its rank more if it
// asks.
void DistributedEvaluation::receive_results(HandOut& hand_out,
                                            std::vector<sbb::TrainingJob>& jobs,
                                            int64_t generation) {
  hand_out.outbox.progress();
  for (;;) {
    int flag = 0;
    MPI_Status st;
    const int code = MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, session_.comm(), &flag, &st);
    if (code != MPI_SUCCESS)
      rank_failed(broken_, "a rank failed during generation " + std::to_string(generation) +
                               " (" + error_text(code) + ")");
    if (!flag) return;
    const int r = st.MPI_SOURCE;
    int count = 0;
    MPI_Get_count(&st, MPI_CHAR, &count);
    std::vector<char> buf(static_cast<size_t>(count));
    const int rc = MPI_Recv(buf.data(), count, MPI_CHAR, r, kResultTag, session_.comm(), MPI_STATUS_IGNORE);
    if (rc != MPI_SUCCESS)
      rank_failed(broken_, "receiving rank " + std::to_string(r) + "'s results: " + error_text(rc));
    bytes_received_ += buf.size();
    hand_out.last_heard[static_cast<size_t>(r)] = hand_out.seconds();
    Reader rd(buf);
    threads_[static_cast<size_t>(r)] = rd.get<int32_t>();
    busy_seconds_[static_cast<size_t>(r)] += rd.get<double>();
    const int want = rd.get<int32_t>();
    const size_t n = read_played(rd, r, jobs);
    hand_out.outstanding[static_cast<size_t>(r)] -= static_cast<int>(n);
    jobs_played_[static_cast<size_t>(r)] += static_cast<int64_t>(n);
    if (want > 0) {
      Writer g;
      hand_out.grant(g, r, want);
      grant_bytes_ += g.bytes().size();
      hand_out.outbox.send(std::move(g.bytes()), r, kGrantTag, session_.comm());
    }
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
  const auto generation_start = std::chrono::steady_clock::now();
  if (threads_.empty()) {
    threads_.assign(static_cast<size_t>(ranks), pool.threads());
    jobs_played_.assign(static_cast<size_t>(ranks), 0);
    busy_seconds_.assign(static_cast<size_t>(ranks), 0.0);
  }
  // 1. The order of hand-out.
  HandOut hand_out(jobs, threads_, generation_start);

  // 2. What the other ranks lack, the jobs, their first grants.
  send_generation(hand_out, state, level, mode, jobs);

  // 3. Rank 0's workers play jobs from the front of the order while its
  //    talker takes the others' results and grants them more, as they come
  //    free. A rank that does not answer within the timeout (counted from
  //    when rank 0's own work is done) is taken for dead: under `mpirun
  //    --enable-recovery` (or a launcher that does not end the job when a
  //    rank dies) nothing else would tell.
  auto seconds = [&] { return hand_out.seconds(); };
  std::vector<double> busy(static_cast<size_t>(pool.threads()), 0.0);  // per worker, seconds
  std::vector<int64_t> played(static_cast<size_t>(pool.threads()), 0);
  auto play_one = [&](int w) {
    const int j = hand_out.take();
    if (j < 0) return Play::none;
    const auto t0 = std::chrono::steady_clock::now();
    sbb::run_training_job(graph, level, jobs[static_cast<size_t>(j)], mode, pool.lanes(w), false);
    busy[static_cast<size_t>(w)] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++played[static_cast<size_t>(w)];
    return Play::played;
  };
  auto talk = [&](bool idle) {
    receive_results(hand_out, jobs, state.generation);
    if (!idle || !hand_out.all_taken()) return true;  // rank 0's own work goes on
    return others_still_playing(hand_out, state.generation);
  };
  try {
    talk_while_playing(pool.threads(), play_one, talk);
  } catch (const std::exception& e) {
    // The other ranks are mid-generation: they cannot be ended in order.
    if (!broken_) rank_failed(broken_, e.what());
    throw;
  }
  for (int w = 0; w < pool.threads(); ++w) {
    busy_seconds_[0] += busy[static_cast<size_t>(w)] / pool.threads();
    jobs_played_[0] += played[static_cast<size_t>(w)];
  }
  if (int r = hand_out.outbox.drain(hand_out.timeout, stop_); r != 0)
    rank_failed(broken_, "rank " + std::to_string(r) + " did not take its jobs in generation " +
                             std::to_string(state.generation) + ": it died or hangs");
  wall_seconds_ += seconds();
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
    // Every job (grants name them by index), then this rank's first grant.
    const size_t njobs = r.get_size();
    std::vector<sbb::TrainingJob> jobs(njobs);
    std::vector<sbb::HostContext> contexts(njobs);
    for (size_t j = 0; j < njobs; ++j) {
      sbb::TrainingJob& job = jobs[j];
      job.host = sbb::find_host(current, r.get<int64_t>());
      if (job.host < 0) throw std::runtime_error("rank 0 named an unknown host");
      contexts[j] = r.get<sbb::HostContext>();
      if (r.get<uint8_t>() != 0) job.context = &contexts[j];
      const bool all = r.get<uint8_t>() != 0;
      if (all)
        for (const sbb::Point& p : points) job.points.push_back(&p);
      for (size_t n = all ? 0 : r.get_size(); n > 0; --n) {
        const int64_t id = r.get<int64_t>();
        auto it = std::lower_bound(points.begin(), points.end(), id,
                                   [](const sbb::Point& p, int64_t v) { return p.id < v; });
        if (it == points.end() || it->id != id) throw std::runtime_error("rank 0 named an unknown point");
        job.points.push_back(&*it);
      }
    }
    Share share(pool.threads());
    for (int k = 1; k < session.size(); ++k) {
      Grant g = read_grant(r, njobs);  // each rank's first grant, in rank order
      if (k == session.rank()) share.take(g);
    }
    sbb::PolicyGraph graph(frozen, current, shape,
                           rc.params.compiled_bids ? sbb::BidEngine::compiled : sbb::BidEngine::interpreter,
                           rc.params.episode_lanes, rc.params.lane_width);
    share.play(session, graph, level, jobs, mode, pool);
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
    if (!quiet_) {
      const DistributedEvaluation& b = *backend_;
      const uint64_t g = static_cast<uint64_t>(std::max<int64_t>(b.generations(), 1));
      std::cerr << "mpi: " << session_.size() << " ranks, " << b.generations()
                << " distributed generations; per generation " << b.bytes_sent() / g
                << " bytes sent to each rank, " << b.grant_bytes() / g << " bytes of grants and "
                << b.bytes_received() / g << " bytes of results received\n"
                << "mpi: jobs played per rank:";
      for (int r = 0; r < session_.size(); ++r) std::cerr << " " << b.jobs_played(r);
      std::cerr << "; busy:";
      for (int r = 0; r < session_.size(); ++r)
        std::cerr << " " << static_cast<int>(std::lround(100.0 * b.busy_seconds(r) / std::max(b.wall_seconds(), 1e-9))) << " %";
      std::cerr << " of the distributed generations' " << std::fixed << std::setprecision(1)
                << b.wall_seconds() << " s\n";
    }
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

// experiments/batch/coordinator.cpp: the coordinator of `sbb batch`:
// checking the batch before touching DIR (the options, every configuration,
// DIR's manifest), planning each trial from its run file, then handing the
// trials out, longest expected first, to this process's LocalRunner and to
// the other ranks, and keeping the manifest and the progress line.
#include "experiments/batch/coordinator.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "base/fs.h"
#include "baselines/run/commands.h"
#include "baselines/run/learner.h"
#include "experiments/batch/local_runner.h"
#include "experiments/batch/trial_check.h"
#include "physics/registry.h"
#include "runfile/run_file.h"
#include "base/config.h"
#include "sbb/run.h"

namespace batch {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// --- the batch's configurations -----------------------------------------------------

// One configuration loaded as a trial of seed `seed` (-1: its own seed) loads it.
struct Loaded {
  std::string name;
  std::string effective;
  sbb::RunConfig rc;
};

Loaded load_config(const BatchOptions& o, const std::string& file, int64_t seed) {
  sbb::Config cfg = sbb::Config::from_file(file);
  for (const std::string& s : o.sets) cfg.set(s);
  if (seed >= 0) cfg.set("run.seed=" + std::to_string(seed));
  std::unique_ptr<sbb::Task> task = physics::make_task(cfg);
  Loaded l;
  if (const std::string kind = baselines::learner_kind(cfg); kind != "sbb")
    l.rc = baselines::read_run_config(cfg, kind, *task, o.generations);  // docs/baselines.md
  else
    l.rc = sbb::read_run_config(cfg, *task, o.generations);
  cfg.root().finish();
  l.name = l.rc.name;
  l.effective = cfg.to_toml();
  return l;
}

double expected_cost(const sbb::RunConfig& rc) {
  const sbb::LearnerParams& p = rc.params;
  double episodes = 0;
  for (const sbb::PhaseConfig& ph : rc.phases)
    if (ph.level != sbb::PhaseConfig::LevelAction::load)
      episodes += static_cast<double>(ph.generations) *
                  (static_cast<double>(p.hgap) * p.psize + static_cast<double>(p.hsize - p.hgap) * p.pgap);
  return episodes + static_cast<double>(rc.evaluation.validation) * p.hsize + rc.evaluation.test;
}

int64_t total_generations(const sbb::RunConfig& rc) {
  int64_t g = 0;
  for (const sbb::PhaseConfig& ph : rc.phases) g += ph.generations;
  return g;
}

// Can files be made in `dir` (or, if it does not exist yet, in its first
// existing ancestor)? Probes by making and removing a file, since access()
// says yes to root even where writing fails; leaves nothing behind.
void check_writable(const std::string& dir) {
  fs::path p = fs::absolute(dir);
  fs::path probe_in = p;
  if (fs::exists(p)) {
    if (!fs::is_directory(p)) throw std::runtime_error("--dir " + dir + ": exists and is not a folder");
  } else {
    for (probe_in = p.parent_path(); !fs::exists(probe_in); probe_in = probe_in.parent_path())
      if (probe_in == probe_in.parent_path()) break;
    if (!fs::is_directory(probe_in))
      throw std::runtime_error("--dir " + dir + ": cannot be created (" + probe_in.string() +
                               " is not a folder)");
  }
  const fs::path probe = probe_in / (".sbb-batch-probe-" + std::to_string(::getpid()));
  int fd = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("--dir " + dir + ": cannot be " +
                             (probe_in == p ? "written" : "created") + " (" + probe_in.string() +
                             ": " + std::strerror(errno) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
}

// Holds DIR/batch.lock for the batch's lifetime: one batch per DIR.
class DirLock {
 public:
  explicit DirLock(const std::string& dir) : lock_((fs::path(dir) / "batch.lock").string()) {
    if (!lock_.held())
      throw std::runtime_error(dir + ": another sbb batch is running on this folder (it holds " +
                               lock_.path() + ")");
  }

 private:
  base::FileLock lock_;
};

// What to do with one trial in this invocation.
struct Plan {
  int trial = -1;            // index into the manifest's trials
  bool run = false;          // start a process for it
  bool resume = false;       // with --resume (its run file has progress)
  bool restart = false;      // its damaged run file is removed first
  double cost = 0;           // expected episodes left (longest first)
  std::string note;          // for --dry-run
};


// --- the coordinator ---------------------------------------------------------------

class Coordinator {
 public:
  Coordinator(const BatchOptions& o, Transport* t, std::ostream& out, std::ostream& err)
      : o_(o), t_(t), out_(out), err_(err) {}

  int run();

 private:
  void prepare();                       // loads, checks, refuses; fills manifest_ and plans_
  // The steps of prepare():
  std::vector<uint64_t> check_options() const;  // the command line; the seeds
  Manifest load_configs();                      // every --config, into loaded_
  void adopt_manifest(const Manifest& now, const std::vector<uint64_t>& seeds);  // DIR's batch
  Plan plan_trial(size_t i);                    // from its run file
  // The steps of run():
  void remove_damaged_files();
  bool run_trials(std::vector<Plan> queue);  // false if interrupted
  void receive_from_ranks(std::map<int, int>& remote_free, int& remote_running);
  int summarize(bool interrupted);           // the exit code
  Job job_for(const Plan& p) const;
  void on_event(const Event& ev);
  void on_end(const JobEnd& e);
  void save(bool force);
  void print_progress(bool force);
  std::string trial_label(const Trial& t) const {
    return t.config + " seed " + std::to_string(t.seed);
  }

  const BatchOptions& o_;
  Transport* t_;
  std::ostream& out_;
  std::ostream& err_;
  std::string dir_;                     // absolute
  Manifest manifest_;
  std::vector<Plan> plans_;             // trials to run, longest first
  std::map<std::string, Loaded> loaded_;  // by config name (its own seed)
  std::vector<std::string> cap_notes_;   // what --generations does to each config
  std::vector<double> fraction_;        // per trial: share of its generations done
  std::vector<double> start_fraction_;
  Clock::time_point started_;
  Clock::time_point last_save_{}, last_print_{};
  bool dirty_ = false;
  bool tty_ = false;
  size_t printed_width_ = 0;
};

// 1. The command line.
std::vector<uint64_t> Coordinator::check_options() const {
  if (o_.jobs == 0 || o_.jobs < -1) throw std::runtime_error("--jobs must be >= 1");
  if (o_.threads < -1) throw std::runtime_error("--threads must be >= 0");
  if (o_.configs.empty()) throw std::runtime_error("sbb batch needs at least one --config FILE");
  if (o_.dir.empty()) throw std::runtime_error("sbb batch needs --dir DIR");
  std::vector<uint64_t> seeds = parse_seeds(o_.seeds);
  if (o_.generations == 0 || o_.generations < -1)
    throw std::runtime_error("--generations must be >= 1");
  return seeds;
}

// 2. Every configuration loads (with --set and --generations), names unique.
Manifest Coordinator::load_configs() {
  Manifest now;
  now.command = o_.command;
  now.sets = o_.sets;
  now.generation_cap = o_.generations;
  for (const std::string& file : o_.configs) {
    Loaded l = load_config(o_, file, -1);
    if (loaded_.count(l.name))
      throw std::runtime_error("--config " + file + ": its [run] name \"" + l.name +
                               "\" is that of another --config; trials of both would write "
                               "the same run files (change the [run] name in one of the files: --set "
                               "applies to every --config alike)");
    ConfigEntry c;
    c.file = file;
    c.name = l.name;
    c.effective = l.effective;
    c.generations = total_generations(l.rc);
    c.expected_cost = expected_cost(l.rc);
    if (o_.generations > 0) {
      // The cap is per phase: a config with fewer phases gets fewer
      // generations in all (Monolithic's one phase against Layered's two).
      BatchOptions uncapped = o_;
      uncapped.generations = -1;
      const Loaded u = load_config(uncapped, file, -1);
      std::string phases;
      for (const sbb::PhaseConfig& ph : l.rc.phases)
        phases += (phases.empty() ? "" : " + ") + std::to_string(ph.generations);
      cap_notes_.push_back("config \"" + l.name + "\": --generations " + std::to_string(o_.generations) +
                           " caps each of its " + std::to_string(l.rc.phases.size()) + " phase(s): " +
                           phases + " = " + std::to_string(c.generations) + " generations a trial (" +
                           std::to_string(total_generations(u.rc)) + " without the cap)");
    }
    now.configs.push_back(c);
    loaded_.emplace(l.name, std::move(l));
  }

  return now;
}

// 3. DIR: writable, and if it holds a batch, the same experiment; the
//    trials of `seeds` added.
void Coordinator::adopt_manifest(const Manifest& now, const std::vector<uint64_t>& seeds) {
  check_writable(o_.dir);
  dir_ = fs::absolute(o_.dir).lexically_normal().string();
  if (fs::exists(manifest_path(dir_))) {
    Manifest old = read_manifest(dir_);
    std::vector<std::string> why;
    for (const ConfigEntry& c : now.configs)
      if (!old.config(c.name)) why.push_back("config \"" + c.name + "\" (" + c.file + ") is not in it");
    for (const ConfigEntry& c : old.configs) {
      if (!now.config(c.name)) {
        why.push_back("its config \"" + c.name + "\" (" + c.file + ") is not given now");
        continue;
      }
      for (const std::string& d : config_differences(c.effective, now.config(c.name)->effective))
        why.push_back("config \"" + c.name + "\": " + d);
    }
    if (!why.empty()) {
      std::string msg = dir_ + " holds a batch of another experiment (" + manifest_path(dir_) + "):";
      for (const std::string& w : why) msg += "\n  " + w;
      msg += "\nuse another --dir, or give the same configs and --set as before";
      throw std::runtime_error(msg);
    }
    // The same experiment: keep its trials (and their history), add new seeds.
    manifest_ = old;
    manifest_.command = now.command;
    manifest_.sets = now.sets;
    manifest_.generation_cap = now.generation_cap;
    for (ConfigEntry& c : manifest_.configs) {
      const ConfigEntry* n = now.config(c.name);
      c.file = n->file;
      c.generations = n->generations;
      c.expected_cost = n->expected_cost;
    }
  } else {
    manifest_ = now;
  }
  for (const ConfigEntry& c : now.configs)
    for (uint64_t s : seeds)
      if (!manifest_.find(c.name, s)) {
        Trial t;
        t.config = c.name;
        t.seed = s;
        manifest_.trials.push_back(t);
      }
  std::stable_sort(manifest_.trials.begin(), manifest_.trials.end(), [&](const Trial& a, const Trial& b) {
    auto idx = [&](const std::string& n) {
      for (size_t i = 0; i < manifest_.configs.size(); ++i)
        if (manifest_.configs[i].name == n) return i;
      return manifest_.configs.size();
    };
    return idx(a.config) != idx(b.config) ? idx(a.config) < idx(b.config) : a.seed < b.seed;
  });
}

// 4. Trial `i` from its run file, not from the manifest: a done one is
//    checked, an interrupted one resumes, a damaged one restarts, a failed
//    one is retried (once in this invocation).
Plan Coordinator::plan_trial(size_t i) {
  Trial& t = manifest_.trials[i];
  const ConfigEntry& c = *manifest_.config(t.config);
  const std::string path = (fs::path(dir_) / t.run_file()).string();
  const std::string effective = load_config(o_, c.file, static_cast<int64_t>(t.seed)).effective;
  FileCheck f = check_run_file(path, t.config, t.seed, effective);
  Plan p;
  p.trial = static_cast<int>(i);
  switch (f.kind) {
    case FileCheck::Kind::complete: {
      const bool was_done = t.state == TrialState::done;
      const Trial keep = t;
      t.state = TrialState::done;
      t.reason.clear();
      t.champion_host = f.results.champion_host;
      t.validation_solved = f.results.validation_solved;
      t.validation_points = f.results.validation_points;
      t.validation_mean_G = f.results.validation_mean_G;
      t.test_solved = f.results.test_solved;
      t.test_points = f.results.test_points;
      t.test_mean_G = f.results.test_mean_G;
      if (was_done && (keep.test_solved != t.test_solved || keep.test_mean_G != t.test_mean_G))
        t.reason = "the manifest's results differed from the run file's; the file's are kept";
      fraction_[i] = 1.0;
      p.note = "done, run file checked";
      break;
    }
    case FileCheck::Kind::incomplete:
      p.run = true;
      p.resume = true;
      fraction_[i] = c.generations > 0 ? static_cast<double>(f.generations) / static_cast<double>(c.generations) : 0.0;
      p.note = "resume after generation " + std::to_string(f.generations);
      break;
    case FileCheck::Kind::damaged:
      p.run = true;
      p.restart = true;
      p.note = "restart: its run file is damaged (" + f.message + ")";
      break;
    case FileCheck::Kind::missing:
      p.run = true;
      p.note = t.state == TrialState::failed ? "retry (it failed: " + t.reason + ")" : "start";
      break;
    case FileCheck::Kind::foreign:
      t.state = TrialState::failed;
      t.reason = f.message;
      p.note = "failed: " + f.message;
      break;
  }
  if (p.run && t.state != TrialState::failed) t.state = TrialState::pending;
  p.cost = c.expected_cost * (1.0 - fraction_[i]);
  return p;
}

void Coordinator::prepare() {
  const std::vector<uint64_t> seeds = check_options();
  adopt_manifest(load_configs(), seeds);
  fraction_.assign(manifest_.trials.size(), 0.0);
  for (size_t i = 0; i < manifest_.trials.size(); ++i) plans_.push_back(plan_trial(i));
  start_fraction_ = fraction_;
}

Job Coordinator::job_for(const Plan& p) const {
  const Trial& t = manifest_.trials[static_cast<size_t>(p.trial)];
  const ConfigEntry& c = *manifest_.config(t.config);
  Job j;
  j.id = p.trial;
  j.config = t.config;
  j.seed = t.seed;
  j.run_file = (fs::path(dir_) / t.run_file()).string();
  j.log_file = (fs::path(dir_) / "logs" / (t.config + "-seed" + std::to_string(t.seed) + ".log")).string();
  const int jobs = o_.jobs > 0 ? o_.jobs : default_jobs();
  const int threads = o_.threads >= 0 ? o_.threads : std::max(1, default_jobs() / jobs);
  j.argv = {o_.program, "run"};
  if (p.resume) {
    j.argv.insert(j.argv.end(), {"--resume", j.run_file});
  } else {
    j.argv.insert(j.argv.end(), {"--config", c.file, "--seed", std::to_string(t.seed)});
    for (const std::string& s : o_.sets) j.argv.insert(j.argv.end(), {"--set", s});
    if (o_.generations > 0) j.argv.insert(j.argv.end(), {"--generations", std::to_string(o_.generations)});
    j.argv.insert(j.argv.end(), {"--out", j.run_file});
  }
  j.argv.insert(j.argv.end(), {"--threads", std::to_string(threads)});
  return j;
}

void Coordinator::save(bool force) {
  if (!force && !dirty_) return;
  if (!force && Clock::now() - last_save_ < std::chrono::seconds(5)) return;
  write_manifest(dir_, manifest_);
  last_save_ = Clock::now();
  dirty_ = false;
}

void Coordinator::on_event(const Event& ev) {
  if (ev.ended) {
    on_end(ev.end);
    return;
  }
  Trial& t = manifest_.trials[static_cast<size_t>(ev.id)];
  t.phase = ev.phase;
  t.generation = ev.generation;
  // The share of the trial's generations done, for the time left.
  const sbb::RunConfig& rc = loaded_.at(t.config).rc;
  int64_t before = 0;
  for (int ph = 0; ph + 1 < ev.phase && ph < static_cast<int>(rc.phases.size()); ++ph)
    before += rc.phases[static_cast<size_t>(ph)].generations;
  const int64_t total = std::max<int64_t>(1, total_generations(rc));
  fraction_[static_cast<size_t>(ev.id)] =
      std::min(1.0, static_cast<double>(before + ev.generation) / static_cast<double>(total));
  dirty_ = true;
}

void Coordinator::on_end(const JobEnd& e) {
  Trial& t = manifest_.trials[static_cast<size_t>(e.id)];
  t.state = e.state;
  t.reason = e.reason;
  t.seconds = e.seconds;
  t.where = e.where;
  t.phase = 0;
  t.generation = 0;
  if (e.state == TrialState::done) {
    t.champion_host = e.results.champion_host;
    t.validation_solved = e.results.validation_solved;
    t.validation_points = e.results.validation_points;
    t.validation_mean_G = e.results.validation_mean_G;
    t.test_solved = e.results.test_solved;
    t.test_points = e.results.test_points;
    t.test_mean_G = e.results.test_mean_G;
    fraction_[static_cast<size_t>(e.id)] = 1.0;
  }
  save(true);
  if (!o_.quiet) {
    std::ostringstream line;
    line << to_string(t.state) << ": " << trial_label(t);
    if (t.state == TrialState::done)
      line << ", validation " << t.validation_solved << "/" << t.validation_points << ", test "
           << t.test_solved << "/" << t.test_points << " (mean G " << t.test_mean_G << ")";
    if (!t.reason.empty()) line << ": " << t.reason;
    line << " [" << t.where << ", " << static_cast<int64_t>(t.seconds + 0.5) << " s]";
    if (tty_ && printed_width_) err_ << "\r" << std::string(printed_width_, ' ') << "\r";
    printed_width_ = 0;
    err_ << line.str() << "\n";
    err_.flush();
  }
}

void Coordinator::print_progress(bool force) {
  if (o_.quiet) return;
  const auto now = Clock::now();
  const auto every = tty_ ? std::chrono::seconds(1) : std::chrono::seconds(30);
  if (!force && now - last_print_ < every) return;
  last_print_ = now;
  int done = 0, running = 0, left = 0, failed = 0;
  std::string phases;
  for (const Trial& t : manifest_.trials) {
    if (t.state == TrialState::done) ++done;
    else if (t.state == TrialState::running) {
      ++running;
      if (phases.size() < 80)
        phases += " " + t.config + "/" + std::to_string(t.seed) +
                  (t.phase > 0 ? ":p" + std::to_string(t.phase) + "g" + std::to_string(t.generation)
                               : std::string(":start"));
    } else if (t.state == TrialState::failed) ++failed;
    else ++left;
  }
  // Time left: expected episodes still to play over the rate so far.
  double work_done = 0, work_left = 0;
  for (size_t i = 0; i < manifest_.trials.size(); ++i) {
    const double cost = manifest_.config(manifest_.trials[i].config)->expected_cost;
    work_done += cost * (fraction_[i] - start_fraction_[i]);
    if (manifest_.trials[i].state != TrialState::failed) work_left += cost * (1.0 - fraction_[i]);
  }
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  std::string eta = "?";
  if (work_done > 0 && elapsed > 1) {
    const long s = static_cast<long>(work_left / (work_done / elapsed) + 0.5);
    char b[32];
    if (s >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
    else if (s >= 60) std::snprintf(b, sizeof b, "%ldm%02lds", s / 60, s % 60);
    else std::snprintf(b, sizeof b, "%lds", s);
    eta = b;
  }
  std::string line = "batch: " + std::to_string(done) + " done, " + std::to_string(running) +
                     " running, " + std::to_string(left) + " left" +
                     (failed ? ", " + std::to_string(failed) + " failed" : "") + " |" + phases +
                     " | left " + eta;
  if (tty_) {
    err_ << "\r" << line;
    if (line.size() < printed_width_) err_ << std::string(printed_width_ - line.size(), ' ');
    printed_width_ = line.size();
  } else {
    err_ << line << "\n";
  }
  err_.flush();
}

// A damaged file is removed with its side files (the run-file library's
// own protocol), once a killed trial writing it has exited.
void Coordinator::remove_damaged_files() {
  for (const Plan& p : plans_) {
    if (!p.restart) continue;
    const std::string path =
        (fs::path(dir_) / manifest_.trials[static_cast<size_t>(p.trial)].run_file()).string();
    wait_for_writer(path, 30.0);
    runfile::remove_run_file(path);
  }
}

// The other ranks' messages so far: free slots, progress, results.
void Coordinator::receive_from_ranks(std::map<int, int>& remote_free, int& remote_running) {
  for (;;) {
    std::optional<Message> m = t_->receive();
    if (!m) break;
    if (m->tag == Tag::ready) remote_free[m->from] += std::stoi(m->data);
    else if (m->tag == Tag::progress) {
      json v = json::parse(m->data);
      Event ev;
      ev.id = v.at("id").get<int>();
      ev.phase = v.at("phase").get<int>();
      ev.generation = v.at("generation").get<int64_t>();
      on_event(ev);
    } else if (m->tag == Tag::result) {
      on_end(job_end_from_json(json::parse(m->data)));
      remote_free[m->from] += 1;
      remote_running -= 1;
    }
  }
}

// Runs the trials of `queue` in its order, here and on the other ranks,
// until all are done or a signal stops them (they then checkpoint).
bool Coordinator::run_trials(std::vector<Plan> queue) {
  size_t next = 0;
  catch_stop_signals();
  started_ = Clock::now();
  const int jobs = o_.jobs > 0 ? o_.jobs : default_jobs();
  LocalRunner local(where_label(t_));
  std::map<int, int> remote_free;   // rank -> trials it can take
  int remote_running = 0;
  bool stopping = false;
  if (!o_.quiet)
    err_ << "batch: " << queue.size() << " of " << manifest_.trials.size() << " trials to run in "
         << dir_ << ", " << jobs << " at a time" << (t_ && t_->size() > 1 ? " per rank over " + std::to_string(t_->size()) + " ranks" : "")
         << "\n";

  auto start_on = [&](int rank) {
    const Plan& p = queue[next++];
    Trial& t = manifest_.trials[static_cast<size_t>(p.trial)];
    t.state = TrialState::running;
    t.attempts += 1;
    t.reason.clear();
    t.where = rank == 0 ? where_label(t_) : "rank " + std::to_string(rank);
    Job j = job_for(p);
    if (rank == 0) local.start(j);
    else {
      t_->send(rank, Tag::assign, to_json(j).dump());
      remote_free[rank] -= 1;
      remote_running += 1;
    }
    save(true);
  };

  for (;;) {
    if (stop_requested() && !stopping) {
      stopping = true;
      local.interrupt_all();
      if (t_)
        for (int r = 1; r < t_->size(); ++r) t_->send(r, Tag::stop, "");
      if (!o_.quiet) err_ << "\nbatch: interrupted; the running trials write checkpoints\n";
    }
    if (!stopping) {
      while (next < queue.size() && local.running() < jobs) start_on(0);
      for (auto& [rank, free] : remote_free)
        while (next < queue.size() && free > 0) start_on(rank);
    }
    for (const Event& ev : local.poll(200)) on_event(ev);
    if (t_) receive_from_ranks(remote_free, remote_running);
    save(false);
    print_progress(false);
    const bool nothing_left = stopping || next >= queue.size();
    if (nothing_left && local.running() == 0 && remote_running == 0) break;
  }
  if (t_)
    for (int r = 1; r < t_->size(); ++r) t_->send(r, Tag::finish, "");
  restore_signals();
  save(true);
  if (!o_.quiet) {
    print_progress(true);
    if (tty_) err_ << "\n";
  }
  return !stopping;
}

// The summary: the table, then the failed trials by name.
int Coordinator::summarize(bool interrupted) {
  print_status(manifest_, out_);
  std::vector<std::string> failed;
  for (const Trial& t : manifest_.trials)
    if (t.state == TrialState::failed) failed.push_back(trial_label(t) + ": " + t.reason);
  if (interrupted) {
    out_ << "interrupted; run the same command again to continue\n";
    return 130;
  }
  if (!failed.empty()) {
    out_ << failed.size() << " trial(s) failed (run the same command again to retry them once):\n";
    for (const std::string& f : failed) out_ << "  " << f << "\n";
    return 1;
  }
  return 0;
}

int Coordinator::run() {
  prepare();
  for (const std::string& note : cap_notes_) out_ << note << "\n";
  if (o_.dry_run) {
    out_ << "batch in " << dir_ << ": " << manifest_.trials.size() << " trials\n";
    for (const Plan& p : plans_) {
      const Trial& t = manifest_.trials[static_cast<size_t>(p.trial)];
      out_ << "  " << trial_label(t) << ": " << p.note << "\n";
    }
    return 0;
  }
  fs::create_directories(dir_);
  DirLock lock(dir_);
  tty_ = ::isatty(2) == 1;
  remove_damaged_files();
  save(true);
  // Longest expected first (ties: manifest order).
  std::vector<Plan> queue;
  for (const Plan& p : plans_)
    if (p.run) queue.push_back(p);
  std::stable_sort(queue.begin(), queue.end(),
                   [](const Plan& a, const Plan& b) { return a.cost > b.cost; });
  const bool interrupted = !run_trials(std::move(queue));
  return summarize(interrupted);
}


}  // namespace

int coordinate(const BatchOptions& options, Transport* transport, std::ostream& out,
               std::ostream& err) {
  Coordinator c(options, transport, out, err);
  return c.run();
}

}  // namespace batch

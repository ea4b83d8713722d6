// experiments/batch/local_runner.cpp: trials as child processes of this
// one (LocalRunner), the wire form of jobs and their ends between ranks, and
// the batch's signal flag.
#include "experiments/batch/local_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "experiments/batch/trial_check.h"

extern char** environ;

namespace batch {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Set by SIGINT/SIGTERM: stop starting trials, interrupt the running ones
// (they checkpoint), record them and exit. The one global of the batch: a
// signal handler can reach nothing else.
std::atomic<bool> g_stop{false};
extern "C" void on_batch_signal(int) { g_stop.store(true); }

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

// The environment of a trial's process: this one's, without what an MPI
// launcher sets (a trial is never itself part of the MPI job).
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    std::string s = *e;
    bool mpi = false;
    for (const char* p : {"OMPI_", "PMIX_", "PMI_", "HYDRA_", "MPI_LOCALRANK", "OPAL_PREFIX_NOT"})
      if (s.rfind(p, 0) == 0) mpi = true;
    if (!mpi) env.push_back(std::move(s));
  }
  return env;
}

}  // namespace

void catch_stop_signals() {
  g_stop.store(false);
  std::signal(SIGINT, on_batch_signal);
  std::signal(SIGTERM, on_batch_signal);
}

bool stop_requested() { return g_stop.load(); }

void restore_signals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

std::string where_label(const Transport* t) {
  std::string w = host_name();
  if (t && t->size() > 1) w += " rank " + std::to_string(t->rank());
  return w;
}

bool parse_progress(const std::string& line, int& phase, int64_t& generation) {
  int p = 0, level = 0;
  long long g = 0, total = 0;
  if (std::sscanf(line.c_str(), "phase %d level %d gen %lld/%lld", &p, &level, &g, &total) != 4)
    return false;
  phase = p;
  generation = g;
  return true;
}

// --- jobs and their ends as messages between ranks ---------------------------------

json to_json(const Job& j) {
  return {{"id", j.id},       {"argv", j.argv},     {"run_file", j.run_file},
          {"log", j.log_file}, {"config", j.config}, {"seed", j.seed}};
}
Job job_from_json(const json& v) {
  Job j;
  j.id = v.at("id").get<int>();
  j.argv = v.at("argv").get<std::vector<std::string>>();
  j.run_file = v.at("run_file").get<std::string>();
  j.log_file = v.at("log").get<std::string>();
  j.config = v.at("config").get<std::string>();
  j.seed = v.at("seed").get<uint64_t>();
  return j;
}

json to_json(const JobEnd& e) {
  return {{"id", e.id},
          {"state", to_string(e.state)},
          {"reason", e.reason},
          {"seconds", e.seconds},
          {"where", e.where},
          {"host", e.results.champion_host},
          {"vs", e.results.validation_solved},
          {"vp", e.results.validation_points},
          {"vg", e.results.validation_mean_G},
          {"ts", e.results.test_solved},
          {"tp", e.results.test_points},
          {"tg", e.results.test_mean_G}};
}
JobEnd job_end_from_json(const json& v) {
  JobEnd e;
  e.id = v.at("id").get<int>();
  e.state = trial_state_from(v.at("state").get<std::string>(), "a rank's result");
  e.reason = v.at("reason").get<std::string>();
  e.seconds = v.at("seconds").get<double>();
  e.where = v.at("where").get<std::string>();
  e.results.champion_host = v.at("host").get<int64_t>();
  e.results.validation_solved = v.at("vs").get<int>();
  e.results.validation_points = v.at("vp").get<int>();
  e.results.validation_mean_G = v.at("vg").get<double>();
  e.results.test_solved = v.at("ts").get<int>();
  e.results.test_points = v.at("tp").get<int>();
  e.results.test_mean_G = v.at("tg").get<double>();
  return e;
}

// --- LocalRunner ---------------------------------------------------------------------

LocalRunner::LocalRunner(std::string where) : where_(std::move(where)), env_(child_environment()) {}

void LocalRunner::start(const Job& job) {
  fs::create_directories(fs::path(job.log_file).parent_path());
  wait_for_writer(job.run_file, 30.0);
  auto c = std::make_unique<Child>();
  c->job = job;
  c->log.open(job.log_file, std::ios::app);
  c->log << "# " << where_ << ":";
  for (const std::string& a : job.argv) c->log << " " << a;
  c->log << "\n";
  c->log.flush();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::vector<char*> argv, envp;
  for (const std::string& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const std::string& e : env_) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // The child: die with the batch (a SIGKILLed batch leaves no trial
    // writing behind it), output into the pipe, then become `sbb run`.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execve(argv[0], argv.data(), envp.data());
    const char msg[] = "sbb: error: cannot start the trial's process\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(fds[1]);
  c->pid = pid;
  c->fd = fds[0];
  c->started = Clock::now();
  children_.push_back(std::move(c));
}

void LocalRunner::interrupt_all() {
  for (auto& c : children_) ::kill(c->pid, SIGTERM);
}

std::vector<Event> LocalRunner::poll(int timeout_ms) {
  std::vector<Event> events;
  if (children_.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    return events;
  }
  std::vector<pollfd> fds;
  for (auto& c : children_) fds.push_back({c->fd, POLLIN, 0});
  int n = ::poll(fds.data(), fds.size(), timeout_ms);
  if (n < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
  for (size_t i = 0; i < children_.size(); ++i) {
    if (n <= 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    Child& c = *children_[i];
    char buf[8192];
    ssize_t got = ::read(c.fd, buf, sizeof buf);
    if (got > 0) {
      c.log.write(buf, got);
      c.log.flush();
      c.partial.append(buf, static_cast<size_t>(got));
      for (size_t nl; (nl = c.partial.find('\n')) != std::string::npos;) {
        std::string line = c.partial.substr(0, nl);
        c.partial.erase(0, nl + 1);
        Event ev;
        if (parse_progress(line, ev.phase, ev.generation)) {
          ev.id = c.job.id;
          events.push_back(ev);
        } else if (line.rfind("sbb: error: ", 0) == 0) {
          c.last_error = line.substr(12);
        }
      }
    } else if (got == 0 || (got < 0 && errno != EINTR && errno != EAGAIN)) {
      c.eof = true;
    }
  }
  // Reap the children whose output ended.
  for (size_t i = 0; i < children_.size();) {
    Child& c = *children_[i];
    if (!c.eof) {
      ++i;
      continue;
    }
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(c.fd);
    Event ev;
    ev.id = c.job.id;
    ev.ended = true;
    ev.end = finish(c, status);
    c.log << "# " << to_string(ev.end.state) << (ev.end.reason.empty() ? "" : ": " + ev.end.reason)
          << "\n";
    events.push_back(std::move(ev));
    children_.erase(children_.begin() + static_cast<long>(i));
  }
  return events;
}

JobEnd LocalRunner::finish(const Child& c, int status) {
  JobEnd e;
  e.id = c.job.id;
  e.where = where_;
  e.seconds = std::chrono::duration<double>(Clock::now() - c.started).count();
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 130 || (WIFSIGNALED(status) && (WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT))) {
    e.state = TrialState::pending;
    e.reason = "interrupted; resumes from its last checkpoint";
    return e;
  }
  if (code == 0) {
    FileCheck f = check_run_file(c.job.run_file, c.job.config, c.job.seed, "");
    if (f.kind == FileCheck::Kind::complete) {
      e.state = TrialState::done;
      e.results = f.results;
      return e;
    }
    e.reason = "the run ended but its run file is not complete: " +
               (f.message.empty() ? std::string("no run file") : f.message);
    return e;
  }
  if (WIFSIGNALED(status))
    e.reason = std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
               ::strsignal(WTERMSIG(status)) + ")";
  else
    e.reason = "exit code " + std::to_string(code);
  if (!c.last_error.empty()) e.reason += ": " + c.last_error;
  e.reason += "; see " + c.job.log_file;
  return e;
}

}  // namespace batch

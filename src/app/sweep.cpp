// `rbcshape sweep`: a study's cases as separate `rbcshape run` processes on the local cores, so
// a crash or a runaway case stays contained; finished cases are skipped on a rerun, interrupted
// ones resume from their checkpoint, and results.csv is rewritten after every case.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "config/study.h"
#include "io/results_csv.h"
#include "io/run_folder.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/interrupt.h"

namespace rbc::app {
namespace {

namespace fs = std::filesystem;

bool finished(const nlohmann::json& s) {
  return s.is_object() && s.value("stop_reason", "") != "interrupted";
}

// The evaluation budget a case asks for now ("" if it keeps the scene's).
std::string budget_of(const config::StudyCase& c) {
  return config::override_value(c.set, "solver.max_evaluations");
}

// A case that ran out of evaluations and whose study now allows more: it continues from its
// checkpoint with the new budget instead of counting as finished.
bool budget_raised(const nlohmann::json& s, const config::StudyCase& c, const fs::path& dir) {
  const std::string b = budget_of(c);
  return finished(s) && s.value("stop_reason", "") == "max_evaluations" && !b.empty() &&
         std::stol(b) > s.value("evaluations", 0L) + 1 && fs::exists(dir / "checkpoint.bin");
}

// A run that stopped before its end (interrupted, or killed) and can continue from its checkpoint.
bool resumable(const fs::path& dir) {
  return fs::exists(dir / "checkpoint.bin") && fs::exists(dir / "config.toml") &&
         !finished(io::read_summary(dir.string()));
}

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

std::string self_executable() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the rbcshape executable (/proc/self/exe)");
  return std::string(buf, static_cast<std::size_t>(n));
}

// Starts one case; its stdout and stderr go to <dir>/log.txt.
pid_t launch(const std::string& exe, const std::vector<std::string>& args, const fs::path& dir, bool single_thread) {
  fs::create_directories(dir);
  const std::string log = (dir / "log.txt").string();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid > 0) return pid;
  // Child: die with the sweep (SIGTERM makes the run checkpoint and stop cleanly).
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  ::signal(SIGINT, SIG_DFL), ::signal(SIGTERM, SIG_DFL);
  if (std::FILE* f = std::fopen(log.c_str(), "a")) {
    ::dup2(::fileno(f), 1), ::dup2(::fileno(f), 2);
  }
  if (single_thread) ::setenv("OMP_NUM_THREADS", "1", 1);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  ::execv(exe.c_str(), argv.data());
  std::perror("rbcshape sweep: exec");
  ::_exit(127);
}

std::string toml_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

}  // namespace

int sweep(const SweepArgs& a) {
  const config::Study st = config::load_study(a.study);
  const fs::path dir = io::output_folder(st.name, st.output_dir, a.out);
  const fs::path cases = dir / "cases";
  fs::create_directories(cases);
  {
    std::ifstream in(a.study);
    std::stringstream text;
    text << in.rdbuf();
    write_file_atomic((dir / "study.toml").string(), text.str());
  }
  const std::string exe = self_executable();
  const int jobs = a.jobs > 0 ? a.jobs : st.jobs;
  const std::size_t n = st.cases.size();
  std::vector<io::CaseOutcome> out(n);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) index[st.cases[i].name] = i;

  std::size_t skipped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path cdir = cases / st.cases[i].name;
    const nlohmann::json s = io::read_summary(cdir.string());
    if (finished(s) && !budget_raised(s, st.cases[i], cdir))
      out[i].state = "done", out[i].note = "from an earlier sweep", ++skipped;
  }
  const std::string results = (dir / "results.csv").string();
  io::write_results(results, st, cases.string(), out);
  if (!a.quiet)
    std::fprintf(stderr, "sweep %s: %zu cases, %zu already finished, %d at a time; results in %s\n", st.name.c_str(), n,
                 skipped, jobs, results.c_str());

  install_interrupt_handlers();
  std::map<pid_t, std::size_t> running;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t completed = skipped;
  bool interrupted = false;
  for (;;) {
    if (interrupt_requested() && !interrupted) {
      interrupted = true;  // each child checkpoints, writes its summary and exits 4
      for (const auto& [pid, i] : running) ::kill(pid, SIGTERM);
    }
    // Start what may start: a continuation waits for its start case, and fails with it.
    for (std::size_t i = 0; !interrupted && i < n && static_cast<int>(running.size()) < jobs; ++i) {
      if (out[i].state != "pending") continue;
      const config::StudyCase& c = st.cases[i];
      const fs::path cdir = cases / c.name;
      std::vector<std::string> args{"run", "--quiet"};
      if (!st.plot) args.push_back("--no-plot");
      if (resumable(cdir)) {
        args.insert(args.end(), {"--resume", cdir.string()});
        out[i].note = "resumed";
      } else if (budget_raised(io::read_summary(cdir.string()), c, cdir)) {
        args.insert(args.end(), {"--resume", cdir.string(), "--set", "solver.max_evaluations=" + budget_of(c)});
        out[i].note = "resumed with a larger budget";
      } else {
        std::string start;
        if (!c.start_from.empty()) {
          const io::CaseOutcome& dep = out[index.at(c.start_from)];
          if (dep.state == "pending" || dep.state == "running") continue;
          start = (cases / c.start_from / "final.ply").string();
          if (dep.state != "done" || !fs::exists(start)) {
            out[i].state = "skipped", out[i].note = "its start case '" + c.start_from + "' has no final mesh";
            ++completed;
            continue;
          }
        }
        fs::remove_all(cdir);  // leftovers of a run that never got to its first checkpoint
        if (!c.scene.empty()) args.push_back(c.scene);
        args.insert(args.end(), {"--out", cdir.string()});
        for (const std::string& kv : config::set_arguments(c.set)) args.insert(args.end(), {"--set", kv});
        if (!start.empty())
          args.insert(args.end(), {"--set", "start.shape=\"file\"", "--set", "start.file=" + toml_string(start)});
      }
      running[launch(exe, args, cdir, jobs > 1)] = i;
      out[i].state = "running";
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    const fs::path cdir = cases / st.cases[i].name;
    io::CaseOutcome& o = out[i];
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const nlohmann::json s = io::read_summary(cdir.string());
    if (finished(s)) {
      o.state = "done";
    } else if (o.exit_code == kInterrupted || (s.is_object() && resumable(cdir))) {
      o.state = "interrupted", o.note = "resumes from its checkpoint when the sweep is run again";
    } else {
      o.state = "failed";
      o.note =
          WIFSIGNALED(status) ? "crashed with signal " + std::to_string(WTERMSIG(status)) : last_line(cdir / "log.txt");
    }
    ++completed;
    io::write_results(results, st, cases.string(), out);
    if (!a.quiet) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "[%zu/%zu] %s: %s", completed, n, st.cases[i].name.c_str(),
                   s.is_object() ? (s.value("converged", false) ? "converged" : s.value("stop_reason", "?").c_str())
                                 : o.state.c_str());
      if (s.is_object())
        std::fprintf(stderr, " (%ld evaluations, %.1f s)", s.value("evaluations", 0L), s.value("wall_time_s", 0.0));
      if (o.state == "failed" || !o.note.empty()) std::fprintf(stderr, ": %s", o.note.c_str());
      std::fprintf(stderr, "  [%.0f s elapsed]\n", t);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (out[i].state == "pending") out[i].state = interrupted ? "interrupted" : "skipped";
  io::write_results(results, st, cases.string(), out);

  int not_converged = 0, failed = 0, left = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const nlohmann::json s = io::read_summary((cases / st.cases[i].name).string());
    if (out[i].state == "done" && !s.value("converged", false)) ++not_converged;
    if (out[i].state == "failed" || out[i].state == "skipped") ++failed;
    if (out[i].state == "interrupted") ++left;
  }
  if (!a.quiet)
    std::fprintf(stderr,
                 "sweep %s: %zu cases: %zu converged, %d not converged, %d failed or skipped, %d interrupted\n%s\n",
                 st.name.c_str(), n, n - not_converged - failed - left, not_converged, failed, left, results.c_str());
  if (interrupted || left) return kInterrupted;
  return not_converged || failed ? kNotConverged : kOk;
}

}  // namespace rbc::app

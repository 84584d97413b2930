// `rbcshape sweep`: a study's cases as separate `rbcshape run` processes, so a crash or a runaway
// case stays contained; finished cases are skipped on a rerun, interrupted ones resume from their
// checkpoint. The whole study runs here on the local cores, or a part of it (--index, --shard) on
// each of many machines, which --collect then gathers into one results.csv.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/sweep_plan.h"
#include "app/sweep_runner.h"
#include "io/run_folder.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/heap_pages.h"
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

// The exit code a sweep recorded for a case's last process (−1: none recorded).
int recorded_exit(const fs::path& dir) {
  std::ifstream in(dir / "exit_status");
  int code = -1;
  in >> code;
  return in ? code : -1;
}

std::string self_executable() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the rbcshape executable (/proc/self/exe)");
  return std::string(buf, static_cast<std::size_t>(n));
}

// OpenMP threads of each case: one unless the study says otherwise; an explicit OMP_NUM_THREADS
// is inherited, and under Slurm the task's CPUs are used. Several single-threaded processes on
// a busy machine are never slower than one oversubscribed multi-threaded one (README, speed).
std::string case_threads(const config::Study& st) {
  if (std::getenv("OMP_NUM_THREADS")) return "";
  if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK")) return slurm;
  return std::to_string(st.threads);
}

// Starts one case; its stdout and stderr go to <dir>/log.txt.
pid_t launch(const std::string& exe, const std::vector<std::string>& args, const fs::path& dir,
             const std::string& threads) {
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
  if (!threads.empty()) ::setenv("OMP_NUM_THREADS", threads.c_str(), 1);
  // Several cases share the cores: an idle OpenMP thread sleeps rather than spins (unless the
  // user said otherwise).
  ::setenv("OMP_WAIT_POLICY", "passive", 0);
  heap_pages::ask_for_next_program();  // the case starts afresh anyway: no start of its own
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

// `--list`: one line per case (index, name, start case or "-", chain), for job-array sizing.
int list_cases(const config::Study& st) {
  const auto chains = continuation_chains(st);
  std::vector<std::size_t> chain_of(st.cases.size());
  for (std::size_t c = 0; c < chains.size(); ++c)
    for (std::size_t i : chains[c]) chain_of[i] = c;
  std::fprintf(stderr, "# %zu cases in %zu continuation chains: index case start_from chain\n", st.cases.size(),
               chains.size());
  for (std::size_t i = 0; i < st.cases.size(); ++i)
    std::printf("%zu %s %s %zu\n", i, st.cases[i].name.c_str(),
                st.cases[i].start_from.empty() ? "-" : st.cases[i].start_from.c_str(), chain_of[i]);
  return kOk;
}

}  // namespace

SweepRunner::SweepRunner(const SweepArgs& a, bool owner)
    : study_(config::load_study(a.study)), exe_(self_executable()), quiet_(a.quiet) {
  dir_ = io::output_folder(study_.name, study_.output_dir, a.out);
  cases_ = (fs::path(dir_) / "cases").string();
  jobs_ = a.jobs > 0 ? a.jobs : study_.jobs;
  if (!owner) return;
  fs::create_directories(cases_);
  std::ifstream in(a.study);
  std::stringstream text;
  text << in.rdbuf();
  write_file_atomic((fs::path(dir_) / "study.toml").string(), text.str());
}

std::string SweepRunner::results_path() const {
  return (fs::path(dir_) / "results.csv").string();
}

void SweepRunner::write_results(const std::vector<io::CaseOutcome>& out) const {
  io::write_results(results_path(), study_, cases_, out);
}

std::vector<io::CaseOutcome> SweepRunner::scan(bool for_running) const {
  std::vector<io::CaseOutcome> out(study_.cases.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const fs::path cdir = fs::path(cases_) / study_.cases[i].name;
    const nlohmann::json s = io::read_summary(cdir.string());
    io::CaseOutcome& o = out[i];
    o.exit_code = recorded_exit(cdir);
    if (finished(s) && !(for_running && budget_raised(s, study_.cases[i], cdir))) {
      o.state = "done", o.note = for_running ? "from an earlier sweep" : "";
    } else if (for_running) {
      o.state = "pending";
    } else if (resumable(cdir) || (s.is_object() && !finished(s))) {
      o.state = "interrupted", o.note = "resumes from its checkpoint when the sweep is run again";
    } else if (o.exit_code > 0) {
      o.state = "failed", o.note = last_line(cdir / "log.txt");
    } else {
      o.state = "missing";
      o.note = fs::exists(cdir) ? "started but not finished (still running, or killed before its first checkpoint)"
                                : "not run yet";
    }
  }
  return out;
}

void SweepRunner::run(std::vector<io::CaseOutcome>& out, const std::vector<bool>& selected, bool write_results_csv,
                      const std::string& tag) {
  const std::vector<config::StudyCase>& cs = study_.cases;
  const std::size_t n = cs.size();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) index[cs[i].name] = i;
  const std::string threads = case_threads(study_);
  const fs::path cases = cases_;

  install_interrupt_handlers();
  std::map<pid_t, std::size_t> running;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t completed = 0, total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    total += selected[i];
    completed += selected[i] && out[i].state != "pending";
  }
  for (;;) {
    if (interrupt_requested() && !interrupted_) {
      interrupted_ = true;  // each child checkpoints, writes its summary and exits 4
      for (const auto& [pid, i] : running) ::kill(pid, SIGTERM);
    }
    // Start what may start: a continuation waits for its start case, and fails with it.
    for (std::size_t i = 0; !interrupted_ && i < n && static_cast<int>(running.size()) < jobs_; ++i) {
      if (!selected[i] || out[i].state != "pending") continue;
      const config::StudyCase& c = cs[i];
      const fs::path cdir = cases / c.name;
      std::vector<std::string> args{"run", "--quiet"};
      if (!study_.plot) args.push_back("--no-plot");
      if (resumable(cdir)) {
        args.insert(args.end(), {"--resume", cdir.string()});
        out[i].note = "resumed";
      } else if (budget_raised(io::read_summary(cdir.string()), c, cdir)) {
        args.insert(args.end(), {"--resume", cdir.string(), "--set", "solver.max_evaluations=" + budget_of(c)});
        out[i].note = "resumed with a larger budget";
      } else {
        std::string start;
        if (!c.start_from.empty()) {
          const std::size_t d = index.at(c.start_from);
          const io::CaseOutcome& dep = out[d];
          if (selected[d] && (dep.state == "pending" || dep.state == "running")) continue;
          start = (cases / c.start_from / "final.ply").string();
          if (dep.state != "done" || !fs::exists(start)) {
            out[i].state = "skipped";
            out[i].note = selected[d] ? "its start case '" + c.start_from + "' has no final mesh"
                                      : "its start case '" + c.start_from +
                                            "' has not finished (it is another task's: --shard keeps chains together)";
            ++completed;
            continue;
          }
        }
        fs::remove_all(cdir);  // leftovers of a run that never got to its first checkpoint
        if (!c.scene.empty()) args.push_back(c.scene);
        args.insert(args.end(), {"--out", cdir.string()});
        // solver.stability = auto means off inside a sweep (the certificate costs about one more solve,
        // docs/stability.md); a case, or the study's own set, that asks for it comes later and wins.
        args.insert(args.end(), {"--set", "solver.stability=\"off\""});
        for (const std::string& kv : config::set_arguments(c.set)) args.insert(args.end(), {"--set", kv});
        if (!start.empty())
          args.insert(args.end(), {"--set", "start.shape=\"file\"", "--set", "start.file=" + toml_string(start)});
      }
      fs::remove(cdir / "exit_status");
      running[launch(exe_, args, cdir, threads)] = i;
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
    const fs::path cdir = cases / cs[i].name;
    io::CaseOutcome& o = out[i];
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    write_file_atomic((cdir / "exit_status").string(), std::to_string(o.exit_code) + "\n");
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
    if (write_results_csv) write_results(out);
    if (!quiet_) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "%s[%zu/%zu] %s: %s", tag.c_str(), completed, total, cs[i].name.c_str(),
                   s.is_object() ? (s.value("converged", false) ? "converged" : s.value("stop_reason", "?").c_str())
                                 : o.state.c_str());
      if (s.is_object())
        std::fprintf(stderr, " (%ld evaluations, %.1f s)", s.value("evaluations", 0L), s.value("wall_time_s", 0.0));
      if (o.state == "failed" || !o.note.empty()) std::fprintf(stderr, ": %s", o.note.c_str());
      std::fprintf(stderr, "  [%.0f s elapsed]\n", t);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (selected[i] && out[i].state == "pending") out[i].state = interrupted_ ? "interrupted" : "skipped";
}

int SweepRunner::tally(const std::vector<io::CaseOutcome>& out, const std::vector<bool>& selected,
                       const std::string& what) const {
  int total = 0, converged = 0, not_converged = 0, failed = 0, left = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!selected[i]) continue;
    ++total;
    const std::string& st = out[i].state;
    if (st == "done") {
      const bool ok = io::read_summary((fs::path(cases_) / study_.cases[i].name).string()).value("converged", false);
      ++(ok ? converged : not_converged);
    } else if (st == "interrupted" || st == "missing") {
      ++left;
    } else {
      ++failed;
    }
  }
  if (!quiet_)
    std::fprintf(stderr,
                 "sweep %s%s: %d cases: %d converged, %d not converged, %d failed or skipped, %d interrupted or "
                 "missing\n",
                 study_.name.c_str(), what.c_str(), total, converged, not_converged, failed, left);
  if (interrupted_ || left) return kInterrupted;
  return not_converged || failed ? kNotConverged : kOk;
}

int sweep(const SweepArgs& a) {
  if (a.list) return list_cases(config::load_study(a.study));
  if (a.mpi) return sweep_mpi(a);
  SweepRunner runner(a);
  const config::Study& st = runner.study();
  if (a.collect) {
    const std::vector<io::CaseOutcome> out = runner.scan(false);
    runner.write_results(out);
    for (std::size_t i = 0; i < out.size() && !a.quiet; ++i)
      if (out[i].state != "done")
        std::fprintf(stderr, "%s: %s%s%s\n", st.cases[i].name.c_str(), out[i].state.c_str(),
                     out[i].note.empty() ? "" : ": ", out[i].note.c_str());
    const int code = runner.tally(out, std::vector<bool>(out.size(), true), " (collected)");
    if (!a.quiet) std::fprintf(stderr, "%s\n", runner.results_path().c_str());
    return code;
  }
  const bool whole = a.selection.kind == Selection::All;
  const std::vector<bool> selected = selected_cases(st, a.selection);
  std::vector<io::CaseOutcome> out = runner.scan(true);
  std::size_t chosen = 0, skipped = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    chosen += selected[i];
    skipped += selected[i] && out[i].state == "done";
  }
  if (whole) runner.write_results(out);
  if (!a.quiet)
    std::fprintf(stderr, "sweep %s: %zu of %zu cases, %zu already finished, %d at a time; %s\n", st.name.c_str(),
                 chosen, out.size(), skipped, a.jobs > 0 ? a.jobs : st.jobs,
                 whole ? ("results in " + runner.results_path()).c_str()
                       : "results.csv is written by `rbcshape sweep STUDY --collect`");
  runner.run(out, selected, whole);
  if (whole) runner.write_results(out);
  const int code = runner.tally(out, selected, whole ? "" : " (this task)");
  if (whole && !a.quiet) std::fprintf(stderr, "%s\n", runner.results_path().c_str());
  return code;
}

}  // namespace rbc::app

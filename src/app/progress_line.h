#pragma once
// One status line on stderr, rewritten in place on a terminal (at most five times a second) and
// printed row by row with --verbose: a solver's history rows, and lines of other long work (the
// stability certificate) in between.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "solver/solver.h"

namespace rbc::app {

/// Shows nothing when quiet; every line when verbose; else, on a terminal, the latest line.
class ProgressLine {
 public:
  ProgressLine(bool quiet, bool verbose) : tty_(!quiet && ::isatty(2)), verbose_(verbose && !quiet) {}
  void operator()(const solver::HistoryRow& h) {
    double t;
    if (!due(t)) return;
    std::fprintf(stderr, "%s iter %7ld  evals %7ld  E %.8g ε  |g|∞ %.3e  %.0f evals/s  %.1f s%s", verbose_ ? "" : "\r",
                 h.iteration, h.evaluations, h.energy, h.gnorm_inf, h.evaluations / std::max(t, 1e-9), t,
                 verbose_ ? "\n" : "   ");
  }
  // A line of its own kind (the certificate's), throttled alike; on a terminal the rest of the
  // longer iteration line it replaces is cleared.
  void status(const std::string& line) {
    double t;
    if (!due(t)) return;
    std::fprintf(stderr, verbose_ ? "%s  %.1f s\n" : "\r%s  %.1f s\033[K", line.c_str(), t);
  }
  ~ProgressLine() {
    if (shown_ && !verbose_) std::fprintf(stderr, "\n");
  }

 private:
  // Whether a line is to be shown now (then t is the time since the start, and the line counts
  // as shown): every one when verbose, else on a terminal at most five a second.
  bool due(double& t) {
    t = seconds();
    if (!verbose_ && (!tty_ || t - last_ < 0.2)) return false;
    last_ = t, shown_ = true;
    return true;
  }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  bool tty_, verbose_, shown_ = false;
  double last_ = -1;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace rbc::app

#pragma once
// What every solver shares besides the problem: history rows, the progress callback, the stop
// checks (interrupt, the problem's evaluation count against the budget) and the final report
// (docs/model.md §8 changes, limit margins).
#include <chrono>

#include "solver/problem.h"
#include "solver/solver.h"

namespace rbc::solver {

class Monitor {
 public:
  Monitor(Problem& problem, const Options& options, const Progress& progress);

  double elapsed() const;

  /// Appends a history row (every options.record_every() iterations, or when forced).
  void record(long iteration, double time, const std::vector<double>& x, const energy::Evaluation& e,
              const std::vector<double>& g, bool force = false);
  /// Sets r.stop_reason and returns true if the run must stop for a reason other than convergence.
  bool must_stop(Result& r) const;
  /// The common stopping rule at the top of an iteration: converged (‖g‖∞ ≤ gtol), interrupted or
  /// out of budget. Sets r.converged / r.stop_reason and returns true to stop.
  bool done(const std::vector<double>& g, Result& r) const;
  /// Sets the tolerance done() applies (options.gtol until then): the kink continuation's stages
  /// stop at their own.
  void set_gtol(double gtol) { gtol_ = gtol; }

  /// Fills the common fields of r from the final state (x, x_previous already in r).
  void finish(Result& r);

 private:
  HistoryRow row(long iteration, double time, const std::vector<double>& x, const energy::Evaluation& e,
                 const std::vector<double>& g);
  Problem& problem_;
  const Options& options_;
  const Progress& progress_;
  double gtol_;
  long last_recorded_ = -1;
  std::vector<HistoryRow> history_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace rbc::solver

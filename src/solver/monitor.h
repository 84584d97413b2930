#pragma once
// What every solver shares: counted evaluations, history rows, the progress callback, the stop
// checks (interrupt, evaluation budget) and the final report (MODEL §8 changes, limit margins).
#include <chrono>

#include "geometry/geometry.h"
#include "solver/solver.h"

namespace rbc::solver {

class Monitor {
 public:
  Monitor(energy::Model& model, const Options& options, const Progress& progress);

  /// U and ∇U at x (over the terms in `mask`), counted.
  energy::Evaluation evaluate(const std::vector<double>& x, std::vector<double>& g, unsigned mask = ~0u);
  long evaluations() const { return evaluations_; }
  /// Counts evaluations made elsewhere (a warm-start phase) into this run's total.
  void add_evaluations(long n) { evaluations_ += n; }
  double elapsed() const;

  /// Appends a history row (every options.record_every iterations, or when forced).
  void record(long iteration, double time, const std::vector<double>& x, const energy::Evaluation& e,
              const std::vector<double>& g, bool force = false);
  /// Sets r.stop_reason and returns true if the run must stop for a reason other than convergence.
  bool must_stop(Result& r) const;
  /// The common stopping rule at the top of an iteration: converged (‖g‖∞ ≤ gtol), interrupted or
  /// out of budget. Sets r.converged / r.stop_reason and returns true to stop.
  bool done(const std::vector<double>& g, Result& r) const;

  /// Fills the common fields of r from the final state (x, x_previous already in r).
  void finish(Result& r);

 private:
  HistoryRow row(long iteration, double time, const std::vector<double>& x, const energy::Evaluation& e,
                 const std::vector<double>& g);
  energy::Model& model_;
  const Options& options_;
  const Progress& progress_;
  geometry::Geometry geom_;
  long evaluations_ = 0;
  long last_recorded_ = -1;
  std::vector<HistoryRow> history_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace rbc::solver

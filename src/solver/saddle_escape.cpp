#include "solver/saddle_escape.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

#include "solver/ipopt_solver.h"
#include "solver/problem.h"
#include "solver/stability.h"
#include "util/interrupt.h"

namespace rbc::solver {
namespace {

// The measures a constrained equilibrium holds (Ipopt: A and V, and ΔA under constrain_delta_a)
// with their values at the equilibrium, and the map that brings a trial point back onto them.
// Along the softest mode a point leaves the constraint set at second order, and there the
// penalty energy is not the constrained one: measured on the extremes matrix's Ipopt saddles
// (kb = 1920, kad = 9e4 and 1.8e5 classic, λ₁ = −3.9 to −0.05 ε/µm²), the unrestored energy rose on
// both sides at every step and no escape was tried.
class Held {
 public:
  Held(Problem& problem, const Result& r, const Options& o) : problem_(problem) {
    if (!r.constrained) return;
    for (energy::Property p : held_measures(o)) {
      const energy::GlobalMeasure& q = problem.global_measure(p);
      measures_.push_back({&q, problem.measure_value(q, r.x)});
    }
  }
  /// Newton steps in the span of the measures' gradients until each is back at its value
  /// (relative 1e-12, at most 5 steps).
  void restore(std::vector<double>& y) const {
    const Eigen::Index n = static_cast<Eigen::Index>(y.size()), m = static_cast<Eigen::Index>(measures_.size());
    if (m == 0) return;
    Eigen::MatrixXd N(n, m);
    Eigen::VectorXd c(m);
    for (int step = 0; step < 5; ++step) {
      double worst = 0;
      for (Eigen::Index k = 0; k < m; ++k) {
        const auto& [q, target] = measures_[k];
        c[k] = problem_.measure_value(*q, y) - target;
        worst = std::max(worst, std::abs(c[k]) / std::max(std::abs(target), 1e-300));
        problem_.measure_gradient(*q, y, std::span<double>(N.col(k).data(), n));
      }
      if (worst <= 1e-12) return;
      const Eigen::VectorXd d = N * (N.transpose() * N).ldlt().solve(c);
      for (Eigen::Index i = 0; i < n; ++i) y[i] -= d[i];
    }
  }

 private:
  Problem& problem_;
  std::vector<std::pair<const energy::GlobalMeasure*, double>> measures_;
};

// The displacement t·m (m scaled to a largest vertex move of 1) that lowers U most along ±m: t
// from 1e-4 of the mean edge up, doubling while U keeps falling, on each side (each trial point
// restored onto the held measures). Small first: under
// an exact-|θ| DIAD term the saddle's quadratic picture holds only until the flattest hinge's θ
// crosses zero (measured, extremes matrix kad = 1.8e5 classic: U rose on both sides at 2 % of
// the edge, λ₁ = −0.10 ε/µm²). Returns 0 when
// neither side lowers U (the saddle is then too shallow to leave at this resolution), and the
// best trial point in `best`. Counts its energy evaluations into `evaluations`.
double escape_step(energy::Model& model, const Held& held, const std::vector<double>& x, const std::vector<double>& m,
                   double e0, double edge, std::vector<double>& best, long& evaluations) {
  double best_t = 0, best_e = e0;
  std::vector<double> y(x.size());
  for (double sign : {1.0, -1.0}) {
    double previous = e0;
    for (double t = 1e-4 * edge; t <= 4 * edge; t *= 2) {
      for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] + sign * t * m[i];
      held.restore(y);
      const double e = model.evaluate(y).total;
      ++evaluations;
      if (!std::isfinite(e) || e >= previous) break;
      previous = e;
      if (e < best_e) best_e = e, best_t = sign * t, best = y;
    }
  }
  return best_t;
}

}  // namespace

void certify_and_escape(energy::Model& model, Result& r, const Options& o, const Minimise& minimise,
                        const Status& status) {
  StabilityOptions so;
  so.modes = o.stability_modes;
  so.progress = status;
  r.stability = certify(model, r, o, so);
  // The run's totals go on through the escapes: every evaluation, solver second and history row.
  long evaluations = r.evaluations;
  double seconds = r.wall_time;  // the certificates' own time is theirs (Stability::wall_time)
  // Only an equilibrium can be a saddle worth leaving: a run that did not converge is reported as
  // it stopped (certify() calls it undecided).
  while (o.escape_saddles && r.converged && r.stability.verdict == "saddle" &&
         static_cast<int>(r.escapes.size()) < kMaxEscapes && !interrupt_requested()) {
    Escape esc;
    esc.eigenvalue = r.stability.lowest.front();
    esc.energy_before = model.evaluate(r.x).total;
    Problem probe(model, r.x);
    const Held held(probe, r, o);
    std::vector<double> start;
    esc.step = escape_step(model, held, r.x, r.stability.softest_mode, esc.energy_before, probe.mean_length(r.x), start,
                           evaluations);
    esc.energy_after = esc.energy_before;
    if (esc.step == 0) {
      r.escapes.push_back(esc);
      break;
    }
    Result next = minimise(start);
    esc.evaluations = next.evaluations;
    evaluations += next.evaluations;
    seconds += next.wall_time;
    r.escapes.push_back(esc);
    if (!next.converged || !(next.energy < esc.energy_before)) break;  // nothing lower: the saddle stays
    r.escapes.back().energy_after = next.energy;
    next.escapes = std::move(r.escapes);
    next.history.insert(next.history.begin(), r.history.begin(), r.history.end());
    r = std::move(next);
    r.stability = certify(model, r, o, so);
  }
  r.evaluations = evaluations;
  r.wall_time = seconds;
}

}  // namespace rbc::solver

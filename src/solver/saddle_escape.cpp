#include "solver/saddle_escape.h"

#include <cmath>

#include "solver/problem.h"
#include "solver/stability.h"
#include "util/interrupt.h"

namespace rbc::solver {
namespace {

// The displacement t·m (m scaled to a largest vertex move of 1) that lowers U most along ±m: t
// from 1e-4 of the mean edge up, doubling while U keeps falling, on each side. Small first: under
// an exact-|θ| DIAD term the saddle's quadratic picture holds only until the flattest hinge's θ
// crosses zero (measured, extremes matrix kad = 1.8e5 classic: U rose on both sides at 2 % of
// the edge, λ₁ = −0.10 ε/µm²). Returns 0 when
// neither side lowers U (the saddle is then too shallow to leave at this resolution). Counts its
// energy evaluations into `evaluations`.
double escape_step(energy::Model& model, const std::vector<double>& x, const std::vector<double>& m, double e0,
                   double edge, long& evaluations) {
  double best_t = 0, best_e = e0;
  std::vector<double> y(x.size());
  for (double sign : {1.0, -1.0}) {
    double previous = e0;
    for (double t = 1e-4 * edge; t <= 4 * edge; t *= 2) {
      for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] + sign * t * m[i];
      const double e = model.evaluate(y).total;
      ++evaluations;
      if (!std::isfinite(e) || e >= previous) break;
      previous = e;
      if (e < best_e) best_e = e, best_t = sign * t;
    }
  }
  return best_t;
}

}  // namespace

void certify_and_escape(energy::Model& model, Result& r, const Options& o, const Minimise& minimise) {
  StabilityOptions so;
  so.modes = o.stability_modes;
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
    esc.step =
        escape_step(model, r.x, r.stability.softest_mode, esc.energy_before, probe.mean_length(r.x), evaluations);
    esc.energy_after = esc.energy_before;
    if (esc.step == 0) {
      r.escapes.push_back(esc);
      break;
    }
    std::vector<double> start = r.x;
    for (std::size_t i = 0; i < start.size(); ++i) start[i] += esc.step * r.stability.softest_mode[i];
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

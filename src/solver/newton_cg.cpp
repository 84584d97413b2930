#include "solver/newton_cg.h"

#include <algorithm>
#include <cmath>

#include "solver/preconditioner.h"
#include "solver/rebuild_rule.h"

namespace rbc::solver {
namespace {

// The step cap in mean edge lengths. lbfgs caps at ½ l̄, but a Newton step comes with the
// curvature along it: the discocyte from the SFS (evaluations, solver s) took at levels 4 / 5 / 6
// 210 / 411 / 938 evaluations (0.20 / 1.36 / 14.3 s) at ½ l̄, 213 / 373 / 685 at 2 l̄, 200 / 308 /
// 992 at 8 l̄ and 217 / 316 / 702 at 32 l̄. 8 l̄ is the fastest at levels 4 and 5, where the
// method pays (src/solver/README.md).
constexpr double kStepCap = 8;
constexpr int kMaxCgIterations = 100;

}  // namespace

Result newton_cg(Problem& problem, const Options& o, const Hooks& hooks, Monitor& mon) {
  constexpr double c1 = 1e-4;
  Result r;
  std::vector<double> x = problem.x(), g, xn, gn;
  long iter = 0;
  if (const Checkpoint* c = hooks.resume) {
    x = c->x, iter = c->iteration;
    problem.add_evaluations(c->evaluations);
  }
  energy::Evaluation e = problem.evaluate(x, g);
  Preconditioner P(problem, o.sigma, o.preconditioner);
  r.preconditioner = P.kind();
  P.rebuild(x);
  r.factorizations = 1;
  const double lbar = problem.mean_length(x), max_step = kStepCap * lbar;
  RebuildRule rebuild_due(o, lbar, P.kind());
  const double g0 = std::sqrt(dot(g, g));
  const std::size_t n = x.size();
  std::vector<double> p(n), res(n), z, d, Hd(n), xh(n), gh;
  xn.resize(n);
  long products = 0;
  auto state = [&] { return Checkpoint{"newton", iter, problem.evaluations(), 0, 0, 0, 0, x, {}, r.x_previous, {}}; };
  while (!mon.done(g, r)) {
    if (rebuild_due.due(iter, P, x)) {
      P.rebuild(x);
      ++r.factorizations;
    }
    // Preconditioned CG on H p = −g from p = 0 (under a normal frame, in the projected space).
    const double gnorm = std::sqrt(dot(g, g));
    const double eta = std::min(0.5, std::sqrt(gnorm / g0));
    std::fill(p.begin(), p.end(), 0.0);
    for (std::size_t i = 0; i < n; ++i) res[i] = -g[i];
    P.apply(res, z);
    problem.project(z);
    d = z;
    double rz = dot(res, z);
    for (int k = 0; k < kMaxCgIterations && problem.evaluations() < o.max_evaluations; ++k) {
      // H d ≈ (∇U(x + h d) − ∇U(x)) / h, the largest coordinate move h‖d‖∞ = 1e-6 l̄: the
      // difference's O(h) error is then far below what CG needs, and the gradient's rounding over
      // h stays ~1e-8 of the curvature.
      const double h = 1e-6 * lbar / std::max(inf_norm(d), 1e-300);
      for (std::size_t i = 0; i < n; ++i) xh[i] = x[i] + h * d[i];
      const bool finite = std::isfinite(problem.evaluate(xh, gh).total);
      ++products;
      for (std::size_t i = 0; i < n; ++i) Hd[i] = (gh[i] - g[i]) / h;
      problem.project(Hd);
      const double dHd = dot(d, Hd);
      if (!finite || !(dHd > 0)) {  // negative curvature (or a barrier within h): stop here
        if (k == 0) p = d;          // the preconditioned steepest descent
        break;
      }
      const double a = rz / dHd;
      for (std::size_t i = 0; i < n; ++i) p[i] += a * d[i], res[i] -= a * Hd[i];
      if (std::sqrt(dot(res, res)) <= eta * gnorm) break;
      P.apply(res, z);
      problem.project(z);
      const double rz_next = dot(res, z);
      const double beta = rz_next / rz;
      rz = rz_next;
      for (std::size_t i = 0; i < n; ++i) d[i] = z[i] + beta * d[i];
    }
    double gp = dot(g, p);
    if (!(gp < 0)) {  // not a descent direction: the preconditioned gradient instead
      P.apply(g, p);
      for (double& v : p) v = -v;
      problem.project(p);
      gp = dot(g, p);
    }
    // Backtracking from the full step, capped, and bounded as lbfgs's (self-avoidance's bound).
    const double a_max = problem.longest_step(x, p);
    double a = std::min({1.0, max_step / std::max(inf_norm(p), 1e-300), a_max});
    bool accepted = false;
    energy::Evaluation en;
    for (int ls = 0; ls < 40 && !accepted; ++ls) {
      for (std::size_t i = 0; i < n; ++i) xn[i] = x[i] + a * p[i];
      en = problem.evaluate(xn, gn);
      // Armijo, or at round-off, where it can no longer be decided; never past a limit.
      const bool lower = en.total <= e.total + c1 * a * gp || std::abs(en.total - e.total) <= 1e-12 * std::abs(e.total);
      accepted = std::isfinite(en.total) && lower && !(en.continued && problem.worst_limit(xn).fraction >= 1);
      if (!accepted) a *= 0.5;
    }
    if (!accepted) {
      r.stop_reason = "line_search";
      r.message = "no step along the Newton direction lowered the energy in 40 halvings; ";
      break;
    }
    r.x_previous = x;
    x.swap(xn);
    g.swap(gn);
    e = en;
    ++iter;
    mon.record(iter, mon.elapsed(), x, e, g);
    if (hooks.checkpoint && o.checkpoint_every > 0 && iter % o.checkpoint_every == 0) hooks.checkpoint(state());
  }
  r.message += std::to_string(products) + " Hessian–vector products; ";
  mon.record(iter, mon.elapsed(), x, e, g, true);
  r.final_state = state();
  r.x = x;
  r.iterations = iter;
  return r;
}

}  // namespace rbc::solver

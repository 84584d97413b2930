#include "solver/nlopt_lbfgs.h"

#include <cmath>
#include <nlopt.hpp>

namespace rbc::solver {
namespace {

struct Context {
  Problem& problem;
  Monitor& mon;
  const Options& o;
  nlopt::opt* opt;
  Result& r;
  double scale, offset;  // NLopt sees (U − offset)/scale
  std::vector<double> x, g, best_x;
  double best_f = INFINITY;
  long calls = 0;
};

// Never throws (the wrapper would swallow the exception and lose x): stops with force_stop.
double objective(unsigned n, const double* xp, double* grad, void* data) {
  auto& c = *static_cast<Context*>(data);
  c.x.assign(xp, xp + n);
  const energy::Evaluation e = c.problem.evaluate(c.x, c.g);
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = c.g[i] / c.scale;
  ++c.calls;
  if (e.total < c.best_f) {
    if (!c.best_x.empty()) c.r.x_previous = c.best_x;
    c.best_f = e.total;
    c.best_x = c.x;
  }
  c.mon.record(c.calls, c.mon.elapsed(), c.x, e, c.g);
  if (inf_norm(c.g) <= c.o.gtol) {
    c.r.converged = true;
    c.r.stop_reason = "gradient";
    c.best_x = c.x;
    c.opt->force_stop();
  } else if (c.mon.must_stop(c.r)) {
    c.opt->force_stop();
  }
  return std::isfinite(e.total) ? (e.total - c.offset) / c.scale : 1e300;
}

}  // namespace

Result nlopt_lbfgs(Problem& problem, const Options& o, Monitor& mon) {
  Result r;
  const std::vector<double> x0 = problem.x();
  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x0.size()));
  // Luksan's L-BFGS takes a unit first step along −∇f. On the stress-free state (|∇U|∞ ~ 4e3 ε/µm)
  // that lands at U ~ 1e27 and its line search gives up after 12 trials. Dividing U by a constant
  // (the minimiser is unchanged; later steps are scale-invariant) makes the first step move no
  // vertex by more than a tenth of a mean edge.
  std::vector<double> g0;
  const energy::Evaluation e0 = problem.evaluate(x0, g0);
  const double scale = std::max(1.0, inf_norm(g0) / (0.1 * problem.mean_length(x0)));
  // Luksan's tests are relative to |f|; a load's −F S (~1e5 ε, a constant offset as far as the
  // minimiser goes) would stop it early, so f is counted from that term's value at the start.
  const double offset = problem.linear_energy(e0);
  Context c{problem, mon, o, &opt, r, scale, offset, {}, {}, {}};
  opt.set_min_objective(objective, &c);
  opt.set_vector_storage(o.memory);
  opt.set_ftol_rel(0);
  opt.set_xtol_rel(0);
  opt.set_maxeval(static_cast<int>(std::min<long>(o.max_evaluations, 2000000000L)));
  // LD_LBFGS ends every run short of our gradient test as "failure" (round-off in its line search),
  // with x still usable; like a user would, restart from the best point while that helps.
  // Restarts run unscaled: near the minimum a scaled gradient falls below Luksan's absolute
  // thresholds, and the first step is no longer a danger there.
  std::vector<double> x = x0;
  int restarts = 0;
  for (double before = INFINITY; r.stop_reason.empty(); ++restarts) {
    double f = 0;
    try {
      const nlopt::result res = opt.optimize(x, f);
      if (res == nlopt::MAXEVAL_REACHED) r.stop_reason = "max_evaluations";
    } catch (const nlopt::forced_stop&) {
      // ours: converged, interrupted or out of budget (stop_reason already set)
    } catch (const std::exception& ex) {
      r.message = std::string("NLopt: ") + ex.what();
    }
    if (!r.stop_reason.empty()) break;
    if ((restarts > 0 && !(c.best_f < before - 1e-12 * std::abs(before))) || restarts >= 50) {
      r.stop_reason = "solver_error";
      r.message += " (no progress after " + std::to_string(restarts) + " restarts)";
      break;
    }
    before = c.best_f;
    x = c.best_x;
    c.scale = 1.0;
  }
  if (restarts > 0) r.message += (r.message.empty() ? "" : "; ") + std::to_string(restarts) + " restarts";
  r.x = c.best_x.empty() ? x0 : c.best_x;
  r.iterations = c.calls;
  return r;
}

}  // namespace rbc::solver

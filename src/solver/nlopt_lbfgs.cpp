#include "solver/nlopt_lbfgs.h"

#include <cmath>
#include <nlopt.hpp>

namespace rbc::solver {
namespace {

struct Context {
  Monitor& mon;
  const Options& o;
  nlopt::opt* opt;
  Result& r;
  std::vector<double> x, g, best_x;
  double best_f = INFINITY;
  long calls = 0;
};

// Never throws (the wrapper would swallow the exception and lose x): stops with force_stop.
double objective(unsigned n, const double* xp, double* grad, void* data) {
  auto& c = *static_cast<Context*>(data);
  c.x.assign(xp, xp + n);
  const energy::Evaluation e = c.mon.evaluate(c.x, c.g);
  if (grad) std::copy(c.g.begin(), c.g.end(), grad);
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
  return std::isfinite(e.total) ? e.total : 1e300;
}

}  // namespace

Result nlopt_lbfgs(energy::Model&, const std::vector<double>& x0, const Options& o, Monitor& mon) {
  Result r;
  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x0.size()));
  Context c{mon, o, &opt, r, {}, {}, {}};
  opt.set_min_objective(objective, &c);
  opt.set_vector_storage(o.memory);
  opt.set_ftol_rel(0);
  opt.set_xtol_rel(0);
  opt.set_maxeval(static_cast<int>(std::min<long>(o.max_evaluations, 2000000000L)));
  std::vector<double> x = x0;
  double f = 0;
  try {
    const nlopt::result res = opt.optimize(x, f);
    if (r.stop_reason.empty()) r.stop_reason = res == nlopt::MAXEVAL_REACHED ? "max_evaluations" : "solver_error";
  } catch (const nlopt::forced_stop&) {
    // ours: converged, interrupted or out of budget (stop_reason already set)
  } catch (const std::exception& ex) {
    if (r.stop_reason.empty()) {
      r.stop_reason = "solver_error";
      r.message = std::string("NLopt: ") + ex.what();
    }
  }
  r.x = c.best_x.empty() ? x0 : c.best_x;
  r.iterations = c.calls;
  return r;
}

}  // namespace rbc::solver

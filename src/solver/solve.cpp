#include <optional>
#include <stdexcept>

#include "solver/ipopt_solver.h"
#include "solver/lbfgs.h"
#include "solver/nlopt_lbfgs.h"
#include "solver/verlet.h"

namespace rbc::solver {

Result solve(energy::Model& continued, const std::vector<double>& x0, const Options& o, const Progress& progress) {
  // Line searches run on the continued laws; the dynamics and Ipopt on the pure ones, where a step
  // past a limit is cut back (Verlet halves Δt; Ipopt treats +inf as an evaluation error).
  std::optional<energy::Model> pure;
  if (o.method == "verlet" || o.method == "ipopt") pure.emplace(continued.with_continuation(false));
  energy::Model& model = pure ? *pure : continued;
  Monitor mon(model, o, progress);
  Result r;
  if (o.method == "lbfgs")
    r = lbfgs(model, x0, o, mon);
  else if (o.method == "nlopt")
    r = nlopt_lbfgs(model, x0, o, mon);
  else if (o.method == "verlet")
    r = verlet(model, x0, o, mon);
  else if (o.method == "ipopt") {
    // Optional phase 1: the penalty equilibrium by preconditioned L-BFGS. Ipopt's Hessian lacks
    // the constraints' curvature, so from the stress-free state it needs ~40x more iterations
    // (level 3: 188 Ipopt iterations, 18 s cold; 3 iterations, 0.5 s warm). Phase 2: Ipopt with
    // A = A0 and V = V0 held exactly.
    std::vector<double> start = x0;
    if (o.ipopt_warm_start) {
      Monitor warm(continued, o, progress);
      const Result w = lbfgs(continued, x0, o, warm);
      start = w.x;
      mon.add_evaluations(warm.evaluations());
      r.message = "warm start: " + std::to_string(warm.evaluations()) + " L-BFGS evaluations (" + w.stop_reason + "); ";
    }
    const std::string warm_note = r.message;
    r = ipopt(model, start, o, mon);
    r.message = warm_note + r.message;
  } else
    throw std::invalid_argument("unknown solver '" + o.method + "'");
  r.method = o.method;
  mon.finish(r);
  return r;
}

}  // namespace rbc::solver

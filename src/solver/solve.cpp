#include <optional>
#include <stdexcept>

#include "solver/ipopt_solver.h"
#include "solver/lbfgs.h"
#include "solver/nlopt_lbfgs.h"
#include "solver/target_staging.h"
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
  // The minimiser starts (lbfgs, and Ipopt's warm phase) approach their targets in stages from far starts; a
  // resumed run is past that. lbfgs and verlet read o.resume themselves (their state is richer).
  std::string note;
  const int stages = !o.resume && (o.method == "lbfgs" || (o.method == "ipopt" && o.ipopt_warm_start))
                         ? target_stages(continued, x0, o)
                         : 0;
  const std::vector<double> start = o.resume     ? o.resume->x
                                    : stages > 1 ? approach_targets(continued, x0, o, stages, progress, mon, note)
                                                 : x0;
  if (o.resume && o.method != "lbfgs" && o.method != "verlet") mon.add_evaluations(o.resume->evaluations);
  if (o.method == "lbfgs") {
    r = lbfgs(model, start, o, mon);
    // A direct start that fails its line search, typically because a strong ADE push drives
    // elements into their barriers from the stress-free shape (the level-4 S IV stage: 63
    // evaluations), is redone from x0 with staged targets, counted in the same budget.
    if (r.stop_reason == "line_search" && stages <= 1 && o.target_stages < 0 && !o.resume) {
      const int retry = stages_needed(continued, x0);
      if (retry > 1) {
        const long direct = mon.evaluations();
        std::string staged;
        const std::vector<double> s = approach_targets(continued, x0, o, retry, progress, mon, staged);
        note =
            "direct start stopped (line_search after " + std::to_string(direct) + " evaluations, counted); " + staged;
        r = lbfgs(model, s, o, mon);
      }
    }
  } else if (o.method == "nlopt")
    r = nlopt_lbfgs(model, start, o, mon);
  else if (o.method == "verlet")
    r = verlet(model, start, o, mon);
  else if (o.method == "ipopt") {
    // Optional phase 1: the penalty equilibrium by preconditioned L-BFGS; from the stress-free
    // state a cold Ipopt needs far more iterations (level 3: 188 Ipopt iterations, 18 s cold;
    // 3 iterations, 0.5 s warm). Phase 2: Ipopt with A = A0 and V = V0 held exactly.
    std::vector<double> ipopt_start = start;
    if (o.ipopt_warm_start) {
      Monitor warm(continued, o, progress);
      Options fresh = o;  // the resumed evaluations are counted once, in mon
      fresh.resume = nullptr;
      const Result w = lbfgs(continued, start, fresh, warm);
      ipopt_start = w.x;
      mon.add_evaluations(warm.evaluations());
      note += "warm start: " + std::to_string(warm.evaluations()) + " L-BFGS evaluations (" + w.stop_reason + "); ";
    }
    r = ipopt(model, ipopt_start, o, mon);
  } else
    throw std::invalid_argument("unknown solver '" + o.method + "'");
  r.message = note + r.message;
  r.method = o.method;
  mon.finish(r);
  if (r.final_state.x.empty()) r.final_state = Checkpoint{o.method, r.iterations, 0, 0, 0, 0, 0, r.x, {}, r.x_previous};
  r.final_state.method = o.method;
  r.final_state.evaluations = r.evaluations;
  if (o.checkpoint) o.checkpoint(r.final_state);
  return r;
}

}  // namespace rbc::solver

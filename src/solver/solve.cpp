#include <optional>
#include <stdexcept>

#include "solver/ipopt_solver.h"
#include "solver/kink_continuation.h"
#include "solver/lbfgs.h"
#include "solver/newton_cg.h"
#include "solver/nlopt_lbfgs.h"
#include "solver/regularisation.h"
#include "solver/saddle_escape.h"
#include "solver/target_staging.h"
#include "solver/verlet.h"

namespace rbc::solver {
namespace {

Result solve_once(energy::Model& continued, const std::vector<double>& x0, const Options& o, const Hooks& hooks) {
  // A fluid membrane has no barriers to stage around and no skeleton to hold its mesh: lbfgs
  // cycles with regularisation between them are the whole run (and Ipopt's warm start).
  if ((o.method == Method::Lbfgs || o.method == Method::Ipopt) && regularise(continued, o))
    return solve_regularised(continued, x0, o, hooks);
  // Line searches run on the continued laws; the dynamics and Ipopt on the pure ones, where a step
  // past a limit is cut back (Verlet halves Δt; Ipopt treats +inf as an evaluation error).
  std::optional<energy::Model> pure;
  if (o.method == Method::Verlet || o.method == Method::Ipopt) pure.emplace(continued.with_continuation(false));
  Problem problem(pure ? *pure : continued, x0);
  // Beside a pure problem, the continued one of its minimiser phases (Ipopt's staging and warm start).
  std::optional<Problem> line_search;
  if (pure) line_search.emplace(continued, x0);
  Problem& minimiser = pure ? *line_search : problem;
  Monitor mon(problem, o, hooks.progress);
  Result r;
  // The minimiser starts (lbfgs, newton, and Ipopt's warm phase) approach their targets in stages from far
  // starts, the stages by lbfgs; a resumed run is past that. lbfgs, newton and verlet read hooks.resume
  // themselves (their state is richer).
  std::string note;
  const int stages = !hooks.resume && stages_targets(o) ? target_stages(minimiser, o) : 0;
  if (hooks.resume)
    problem.set_x(hooks.resume->x);
  else if (stages > 1)
    problem.set_x(approach_targets(minimiser, x0, o, stages, hooks.progress, note));
  if (pure) problem.add_evaluations(line_search->evaluations());
  if (hooks.resume && o.method != Method::Lbfgs && o.method != Method::Verlet && o.method != Method::Newton)
    problem.add_evaluations(hooks.resume->evaluations);
  switch (o.method) {
    case Method::Lbfgs: {
      // A direct start that fails its line search, typically because a strong ADE push drives
      // elements into their barriers from the stress-free shape (the level-4 S IV stage: 63
      // evaluations), is redone from x0 with staged targets, counted in the same budget. Such a
      // start does not restart its failed line search: pushed on directly, S IV cold converged to
      // a self-intersecting double invagination, where the staged path reaches the targets as a
      // cup. A failure at the DIAD kink is not a barrier's: it goes to the corner continuation.
      const int retry = stages <= 1 && o.target_stages < 0 && !hooks.resume ? stages_needed(problem, x0) : 0;
      Options first_try = o;
      first_try.line_search_restart = retry <= 1;
      r = lbfgs(problem, first_try, hooks, mon);
      if (r.stop_reason == "line_search" && retry > 1 && !stopped_at_kink(problem, o, r)) {
        const long direct = problem.evaluations();
        std::string staged;
        problem.set_x(approach_targets(problem, x0, o, retry, hooks.progress, staged));
        note =
            "direct start stopped (line_search after " + std::to_string(direct) + " evaluations, counted); " + staged;
        r = lbfgs(problem, o, hooks, mon);
        // The staged path can fail too (S IV at level 3: its stages end pressed against the spring
        // barrier, 41 crossing face pairs, E = 2.3e5 ε): the direct start is then pushed on, with
        // its line search restarted (level 3: converged, 13 507 evaluations in all, to a state 10 %
        // short of V0 with E = 2.2e5 ε: the level-3 mesh cannot hold S IV's push within the limits).
        if (r.stop_reason == "line_search" && !stopped_at_kink(problem, o, r)) {
          note += "staged path stopped (line_search after " + std::to_string(problem.evaluations() - direct) +
                  " evaluations, counted); direct start again with line-search restarts; ";
          problem.set_x(x0);
          r = lbfgs(problem, o, hooks, mon);
        }
      }
      if (r.stop_reason == "stalled" && r.preconditioner != PreconditionerKind::Full &&
          !stopped_at_kink(problem, o, r)) {
        // The vertex preconditioner drops the bending hinges' 2-ring couplings and the blocks'
        // anisotropy, the hinge one the anisotropy; where that leaves the iteration crawling (the
        // level-3 kb = 9600 case: a stall at 1416 evaluations, 5.5 ε above the minimum, that
        // rounding alone can bring or take away), it goes on from the stalled point with the full
        // Gauss–Newton matrix.
        note += "stalled with the " + std::string(preconditioner_name(r.preconditioner)) + " preconditioner after " +
                std::to_string(problem.evaluations()) + " evaluations; continued with the full one; ";
        Options full = o;
        full.preconditioner = PreconditionerKind::Full;
        Checkpoint from{"lbfgs", r.iterations, 0, 0, 0, 0, 0, r.x, {}, r.x_previous, {}};
        Hooks continued_hooks = hooks;
        continued_hooks.resume = &from;
        const int factorizations = r.factorizations;
        r = lbfgs(problem, full, continued_hooks, mon);
        r.factorizations += factorizations;
      }
      if (stopped_at_kink(problem, o, r)) r = continue_through_kink(problem, o, hooks, mon, r);
      break;
    }
    case Method::Nlopt:
      r = nlopt_lbfgs(problem, o, mon);
      break;
    case Method::Newton:
      r = newton_cg(problem, o, hooks, mon);
      break;
    case Method::Verlet:
      r = verlet(problem, o, hooks, mon);
      break;
    case Method::Ipopt:
      // Optional phase 1: the penalty equilibrium by preconditioned L-BFGS; from the stress-free
      // state a cold Ipopt needs far more iterations (level 3: 188 Ipopt iterations, 18 s cold;
      // 3 iterations, 0.5 s warm). Phase 2: Ipopt with A = A0 and V = V0 held exactly.
      if (o.ipopt_warm_start) {
        const long before = minimiser.evaluations();
        minimiser.set_x(problem.x());
        Monitor warm(minimiser, o, hooks.progress);
        Result w = lbfgs(minimiser, o, {}, warm);
        if (stopped_at_kink(minimiser, o, w)) w = continue_through_kink(minimiser, o, {}, warm, w);
        problem.set_x(w.x);
        problem.add_evaluations(minimiser.evaluations() - before);
        note += "warm start: " + std::to_string(minimiser.evaluations() - before) + " L-BFGS evaluations (" +
                w.stop_reason + "); ";
      }
      r = ipopt(problem, o, mon);
      break;
  }
  r.message = note + r.message;
  r.method = o.method;
  mon.finish(r);
  const std::string name(method_name(o.method));
  if (r.final_state.x.empty()) r.final_state = Checkpoint{name, r.iterations, 0, 0, 0, 0, 0, r.x, {}, r.x_previous, {}};
  r.final_state.method = name;
  r.final_state.evaluations = r.evaluations;
  if (hooks.checkpoint) hooks.checkpoint(r.final_state);
  return r;
}

}  // namespace

Result solve(energy::Model& continued, const std::vector<double>& x0, const Options& o, const Hooks& hooks) {
  Result r = solve_once(continued, x0, o, hooks);
  // The certificate needs the model's mesh: after edge flips (a regularised fluid run) the caller
  // certifies on the adopted mesh (app/prepared_scene.h).
  if (o.stability != StabilityMode::On || r.stop_reason == "interrupted" || !r.faces.empty()) return r;
  Hooks again;  // an escape's minimisation starts afresh: no resume, its progress shown
  again.progress = hooks.progress;
  const Minimise minimise_from = [&](const std::vector<double>& start) {
    Options fresh = o;
    fresh.target_stages = 0;  // a step off an equilibrium is next to the targets
    return solve_once(continued, start, fresh, again);
  };
  certify_and_escape(continued, r, o, minimise_from, hooks.status);
  if (hooks.checkpoint && !r.escapes.empty()) hooks.checkpoint(r.final_state);
  return r;
}

}  // namespace rbc::solver

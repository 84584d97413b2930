#pragma once
#include "solver/monitor.h"

namespace rbc::solver {

/// Truncated Newton (line-search Newton–CG, `solver.method = "newton"`): at each iterate,
/// preconditioned conjugate gradients on ∇²U p = −∇U, with Hessian–vector products by forward
/// differences of the analytic gradient (one evaluation each) and the lbfgs preconditioner
/// (rebuilt every options.precondition_every iterations) as the CG preconditioner, stopped at the
/// Eisenstat–Walker tolerance ‖r‖ ≤ min(½, √(‖∇U‖/‖∇U₀‖)) ‖∇U‖ or at negative curvature; then
/// a backtracking Armijo search that, like lbfgs's, never accepts a point past a limit.
/// Where it is faster than lbfgs and where not: src/solver/README.md. Starts at problem.x() (or
/// hooks.resume: x and the count).
Result newton_cg(Problem& problem, const Options& o, const Hooks& hooks, Monitor& mon);

}  // namespace rbc::solver

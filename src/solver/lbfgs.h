#pragma once
#include "solver/monitor.h"

namespace rbc::solver {

/// Preconditioned L-BFGS (src/solver/README.md): two-loop recursion with H0 = P⁻¹ (P the
/// Gauss–Newton + Woodbury preconditioner, rebuilt every options.precondition_every iterations),
/// and a weak-Wolfe line search that accepts approximate-Wolfe steps once f is at round-off.
/// Starts at problem.x() (or hooks.resume).
Result lbfgs(Problem& problem, const Options& o, const Hooks& hooks, Monitor& mon);

}  // namespace rbc::solver

#pragma once
#include "solver/monitor.h"

namespace rbc::solver {

/// Preconditioned L-BFGS (MINIMISER_PROBE §6): two-loop recursion with H0 = P⁻¹ (P the
/// Gauss–Newton + Woodbury preconditioner, rebuilt every options.precondition_every iterations),
/// and a weak-Wolfe line search that accepts approximate-Wolfe steps once f is at round-off.
Result lbfgs(energy::Model& model, const std::vector<double>& x0, const Options& o, Monitor& mon);

}  // namespace rbc::solver

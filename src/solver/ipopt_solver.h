#pragma once
#include "solver/monitor.h"

namespace rbc::solver {

/// The constrained formulation: total area and volume as hard equality constraints A = A0,
/// V = V0 (with options.constrain_delta_a also ΔA = ΔA0), every other active term as the
/// objective. The Hessian is the Gauss–Newton matrix of the objective's element terms (the
/// same blocks that precondition L-BFGS); the global terms' rank-one parts and the constraints'
/// curvature are left out (they are dense or indefinite), so convergence is linear, not
/// quadratic. MUMPS with pivot order 6; one solve per process (Ipopt 3.11 is not thread-safe).
Result ipopt(Problem& problem, const Options& o, Monitor& mon);

}  // namespace rbc::solver

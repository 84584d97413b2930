#pragma once
#include "solver/monitor.h"

namespace rbc::solver {

/// The constrained formulation: total area and volume as hard equality constraints A = A0,
/// V = V0 (with options.constrain_delta_a also ΔA = ΔA0), every other active term as the
/// objective. The Hessian is the Gauss–Newton matrix of the objective's element terms (the
/// same blocks that precondition L-BFGS), the lifted global terms on their own variables, and, in a
/// first attempt of 150 iterations, the A and V constraints' curvature (a second attempt goes
/// without it; ipopt_solver.cpp says why); convergence is linear, not quadratic. At the DIAD |θ|
/// kink |θ| is split (solver/split_hinges.h). MUMPS with pivot order 6; one solve per process
/// (Ipopt 3.11 is not thread-safe).
Result ipopt(Problem& problem, const Options& o, Monitor& mon);

/// The measures Ipopt holds as constraints: A and V, and ΔA under options.constrain_delta_a (the
/// stability certificate and the saddle escape of a constrained equilibrium hold the same).
std::vector<energy::Property> held_measures(const Options& o);

}  // namespace rbc::solver

#pragma once
#include "solver/monitor.h"

namespace rbc::solver {

/// Damped Newtonian dynamics m ẍ = F − μ ẋ by velocity Verlet (docs/model.md §7, Eq. 5), the paper's path.
/// The problem's model should use the pure laws: a step that takes any element past a limit gives +inf, and
/// is redone with half the time step (the limit guard). Stops on ‖F‖∞ ≤ gtol, or at t_max.
Result verlet(Problem& problem, const Options& o, const Hooks& hooks, Monitor& mon);

}  // namespace rbc::solver

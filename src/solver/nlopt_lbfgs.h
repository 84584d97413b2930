#pragma once
#include "solver/monitor.h"

namespace rbc::solver {

/// Plain NLopt LD_LBFGS on x: the baseline a user would try first. Stops on our own ‖∇U‖∞ test
/// through force_stop (LD_LBFGS reports every other stop as failure, even where x is usable).
Result nlopt_lbfgs(Problem& problem, const Options& o, Monitor& mon);

}  // namespace rbc::solver

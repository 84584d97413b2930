#pragma once
#include "solver/monitor.h"

namespace rbc::solver {

/// Plain NLopt LD_LBFGS on x: the baseline a user would try first. Stops on our own ‖∇U‖∞ test
/// through force_stop (LD_LBFGS reports every other stop as failure; DEPS.md §4).
Result nlopt_lbfgs(energy::Model& model, const std::vector<double>& x0, const Options& o, Monitor& mon);

}  // namespace rbc::solver

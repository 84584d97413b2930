#pragma once
// Staged deflation for starts far from the stress-free reference (a sphere, a file).
//
// A sphere that must lose 40 % of its volume at constant area buckles. With the whole volume
// penalty on at once (U ≈ 6e5 ε at the level-4 sphere, almost all of it volume) the first few
// steps crush it, and the axis it flattens along is picked by round-off rather than by the
// springs, whose reference prefers the stress-free spheroid's axis. The exact level-3 and level-4
// spheres so land in a sheared disc (U = 8037 against 4330 ε at level 4, its axis along x,
// ~450 hinges pinned at θ ≈ 0) where L-BFGS stalls. Stepping the volume target down
// geometrically, each stage relaxed loosely, lets the springs choose the axis: the same scenes
// then reach the discocyte at levels 3, 4 and 5.
#include <string>
#include <vector>

#include "solver/monitor.h"

namespace rbc::solver {

/// Stages for options.deflation_stages = −1: none if every vertex of x0 lies within half a mean
/// reference edge of the reference (after removing the centroid shift: the stress-free start,
/// perturbed or not), else enough that each stage changes V by at most 15 %.
int deflation_stages(const energy::Model& model, const std::vector<double>& x0, const Options& options);

/// Runs the intermediate stages (volume targets between V(x0) and V0, each to ‖∇U‖∞ ≤ 0.1 ε/µm:
/// they only steer the path) and returns the final stage's start. Their evaluations are added
/// to `mon`; `note` says what was done. An interrupted stage ends the staging early.
std::vector<double> deflate(const energy::Model& model, const std::vector<double>& x0, const Options& options,
                            int stages, const Progress& progress, Monitor& mon, std::string& note);

}  // namespace rbc::solver

#pragma once
// Staged targets for starts far from the stress-free reference (a sphere, a file, another
// case's final shape).
//
// A sphere that must lose 40 % of its volume at constant area buckles. With the whole volume
// penalty on at once (U ≈ 6e5 ε at the level-4 sphere, almost all of it volume) the first few
// steps crush it, and the axis it flattens along is picked by round-off rather than by the
// springs, whose reference prefers the stress-free spheroid's axis. The exact level-3 and level-4
// spheres so land in a sheared disc (U = 8037 against 4330 ε at level 4, its axis along x,
// ~450 hinges pinned at θ ≈ 0) where L-BFGS stalls. Stepping the volume target down
// geometrically, each stage relaxed loosely, lets the springs choose the axis: the same scenes
// then reach the discocyte at levels 3, 4 and 5.
//
// The area-difference targets are staged the same way. From the discocyte (ΔA = 0.171) to an
// echinocyte target ΔA0 = 0.8 the DDAD energy at the start is 1.6e6 ε, 400× the bending energy;
// the first steps then drive the springs into their barrier and L-BFGS stops there (level 4,
// hybrid k̂: V fell from 93.7 to 75.9 in 76 evaluations). In stages of at most 25 % the same case
// walks through the echinocyte series instead (a quasi-static protocol, like a slowly changing
// medium).
#include <optional>
#include <string>
#include <vector>

#include "solver/monitor.h"

namespace rbc::solver {

/// Whether the method approaches its targets in stages (run by lbfgs): lbfgs, newton, and Ipopt's warm phase.
bool stages_targets(const Options& options);

/// Stages for options.target_stages = −1: none if the start lies inside the limits of the scene's
/// targets and every vertex of it within half a mean reference edge of the reference (after
/// removing the centroid shift: the stress-free start, perturbed or not); else enough that no
/// stage changes V by more than 15 % or an active ADE target (ΔA0, ΔA0′) by more than 25 %, counted
/// from the start's own V, ΔA, ΔA′.
int target_stages(Problem& problem, const Options& options);

/// The stages the targets need from x0 (≤ 15 % in V, ≤ 25 % in ΔA0, ΔA0′ each), whatever the
/// start; 0 if one step will do. solve() uses it when a direct start fails (see solve.cpp).
int stages_needed(Problem& problem, const std::vector<double>& x0);

/// The targets of the first stage a run from the problem's coordinates takes, or none if it takes
/// none. A start outside the limits its scene's targets set (an echinocyte's DDAD barrier at
/// ΔA > βL ΔA0, reached from the discocyte's ΔA) is a fair start when it lies inside this first
/// stage's: the run never evaluates it at the final targets' pure law.
std::optional<energy::ModelParams> first_stage(Problem& problem, const Options& options);

/// Runs the intermediate stages (targets between the start's values and the scene's, each stage
/// to ‖∇U‖∞ ≤ 0.1 ε/µm: they only steer the path) and returns the final stage's start. Their
/// evaluations are added to the problem's; `note` says what was done. An interrupted stage ends the
/// staging early.
std::vector<double> approach_targets(Problem& problem, const std::vector<double>& x0, const Options& options,
                                     int stages, const Progress& progress, std::string& note);

}  // namespace rbc::solver

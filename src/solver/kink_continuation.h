#pragma once
// The exact |θ| of the DIAD term (docs/model.md §6) has a corner at θ = 0. Where the minimum puts
// hinges exactly there (a flat rim, a stretched cell's folded side), ∇U does not exist, a smooth
// minimiser stalls with ‖∇U‖∞ ~ 100 ε/µm, and no point meets ‖∇U‖∞ ≤ gtol. The remedy here is a
// continuation on a local smoothing of the corner: |θ| → a quartic where |θ| < w that meets |θ|
// to second order at ±w, exact elsewhere (energy::DiadMeasure::corner), for w = 1e-3, 1e-4, …,
// 1e-7 rad, each stage warm-started from the last, with the full Gauss–Newton preconditioner (it
// carries the 1/w curvature) and a 1000-iteration stall window (a stage starts next to its
// minimum). Once w ≤ 1e-5 every smoothed hinge is a corner hinge, and each stage (run to gtol/2)
// is judged on the exact energy by the subgradient rule: at corner hinges (|θ| < 1e-5 rad) the
// DIAD term may contribute any s_j ∈ [−1, 1] times its weight U′ D0 l_j ∇θ_j, and the state is
// stationary when some choice of s makes ‖∇U‖∞ ≤ gtol. The stage's own s_j = d|θ_j|_w/dθ is such a
// choice (its stationarity is the smoothed one), so the residual is computed with it. The first
// stage that passes ends the continuation; if none does, the state with the smallest residual is
// returned, not converged.
//
// Why local: the model's own smoothing √(θ² + ϵ²) − ϵ lowers every curved hinge's |θ| by ϵ, so
// ΔA′ and U′ shift with ϵ·Σl and the smoothed minimum misses the exact one by that much (measured
// at ks = 6e4, level 3: residual 1.4e-3 ε/µm at ϵ = 1e-7, and the ϵ = 1e-8 stage stalled). The local
// form changes ΔA′ only by 3w/8 per corner hinge.
//
// Chosen over an active set (hinges held flat in the line search) because it reuses the
// minimiser, its preconditioner (which carries the smoothed |θ|'s curvature) and its stop rule
// unchanged, and because each stage is a smooth problem with a known answer.
#include "solver/monitor.h"

namespace rbc::solver {

/// The model's DIAD term when it has the exact |θ| (kink width 0), else null.
const energy::GlobalTerm* exact_diad(const energy::Model& m);

/// Whether `r` stopped at the kink (stalled, or a failed line search, with hinges at θ = 0 under
/// an exact-|θ| DIAD term) and the options ask for the continuation.
bool stopped_at_kink(Problem& problem, const Options& o, const Result& r);

/// Runs the continuation from r.x and returns the final result, with r.kink filled in; converged
/// when the subgradient residual is ≤ gtol. The problem's model is the exact one again on return.
Result continue_through_kink(Problem& problem, const Options& o, const Hooks& hooks, Monitor& mon,
                             const Result& stalled);

/// The subgradient residual at x on the exact model (see above), with the corner hinges.
KinkStop kink_residual(Problem& problem, const std::vector<double>& x, double smoothing);

}  // namespace rbc::solver

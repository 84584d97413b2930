#pragma once
// Is an equilibrium a minimum? The k lowest eigenvalues of the energy's Hessian at x, with the
// six rigid-body modes (exact zero modes of every term) projected out, and for a constrained
// equilibrium (Ipopt: A and V held) the Lagrangian's Hessian on the constraints' tangent space.
// Products with the Hessian come from central differences of the analytic gradient
// (hessian_product.h); the eigenpairs from LOBPCG (lobpcg.h) preconditioned by the full
// Gauss–Newton factorisation (preconditioner.h). Chosen by measurement over Spectra's
// matrix-free Lanczos, which at 2562 vertices had not converged the lowest eigenvalue after 6064
// gradient evaluations (20 s) where LOBPCG needs ~80 (docs/stability.md).
//
// The verdict: minimum when the converged λ_min > tolerance; saddle when λ_min < −tolerance, which
// holds before convergence too (a Ritz value is an upper bound of the lowest eigenvalue); else
// undecided, and always for a run that did not converge (not an equilibrium). The tolerance is the
// eigenvalue's own uncertainty: the change of the softest mode's Rayleigh quotient when the difference step is doubled
// (the O(h²) error), times 10, and at least 1e-8 of the spectrum's scale (the Rayleigh quotient of a random vector,
// about its mean eigenvalue).
//
// Two kinds of state need more than the plain Hessian:
// - an exact-|θ| DIAD term with hinges at its corner (|θ| < 1e-5 rad, where the kink continuation
//   leaves them): there U has no Hessian, and moving such a hinge off θ = 0 raises U at first
//   order (the subgradient rule holds), so those hinges are held flat: constraints θ_j = 0 whose
//   ∇θ is projected out, whose pull is a fitted multiplier μ_j (so their curvature −μ_j ∇²θ_j is
//   in the Hessian, hessian_product.h), and inside whose corner the products use the kink
//   continuation's quartic of width w = min(1e-3, ½ the smallest other |θ|) rad (reported as
//   corner_smoothing_rad), which keeps the products linear. The difference step is made small
//   enough that no other hinge's θ crosses zero. Holding them is the honest reading of a corner;
//   an ϵ-smoothing of the whole term would put an eigenvalue ~U′ D0 l / ϵ there, and where U′ < 0
//   (DIAD pushing ΔA′ up) a large negative one that depends only on ϵ (measured at the level-4
//   discocyte with ϵ = 1e-3 rad on the hinges with |θ| < 1e-3: λ_min = −2.8e4 ε/µm² against +1.25
//   exact).
// - a fluid membrane (the regulariser ran): the certificate is taken in the normal frame, since
//   tangential moves only reparametrise the surface and the stop rule holds along the normals.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "energy/model.h"
#include "solver/solver.h"

namespace rbc::solver {

struct StabilityOptions {
  int modes = 2;                     // k: how many of the lowest eigenvalues
  int guards = 1;                    // extra LOBPCG vectors (speed the k-th when it clusters with the next)
  int max_iterations = 300;          // LOBPCG iterations
  double residual_tolerance = 1e-2;  // ‖Hv − λv‖ ≤ this · max(|λ|, 1e-8 scale): λ to ~1e-4 relative
  Status progress;                   // a line at the preconditioner and at each LOBPCG iteration (none if empty)
};

/// The six rigid-body modes at x (3 translations, 3 rotations about the centroid), orthonormal.
Eigen::MatrixXd rigid_modes(const std::vector<double>& x);

/// The certificate of `model` at r.x: r.constrained holds A and V (and ΔA under
/// o.constrain_delta_a), r.regularisation.used takes it in the normal frame.
Stability certify(energy::Model& model, const Result& r, const Options& o, const StabilityOptions& so = {});

}  // namespace rbc::solver

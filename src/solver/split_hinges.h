#pragma once
// Ipopt at the |θ| kink. A Newton-type method cannot converge where the exact DIAD measure
// ΔA′ = D0 Σ l_j |θ_j| has hinges at θ_j = 0 or crossing it: its constraint Jacobian jumps there,
// and the warm start leaves dozens of hinges exactly there (a flat rim, a stretched cell's folded
// side) or next to it. Where the DIAD term pushes ΔA′ down (U′ = dU/dΔA′ > 0, the convex corner,
// the only one a minimum can sit on) the ℓ1 split makes the problem smooth and exact: two variables
// p_j, n_j ≥ 0 per hinge, the constraint θ_j(x) − p_j + n_j = 0, and l_j (p_j + n_j) in ΔA′ in
// place of l_j |θ_j|. Raising p_j + n_j above |θ_j| only costs energy, so at a minimum one of p_j,
// n_j is zero and the split equals |θ_j|; the multiplier μ_j of the hinge's row lies in [−b_j, b_j],
// b_j = U′ D0 l_j, which is the subgradient rule of docs/model.md §6 with s_j = μ_j / b_j. Where U′ < 0
// the split would raise ΔA′ for free (p_j = n_j > 0), so it is not made: that corner is concave,
// and no minimum sits on it.
//
// Every hinge is split, not only those at the corner: at level 3, ks = 2.4e4, splitting the 64
// hinges with |θ| < 1e-3 rad at the start still left Ipopt cycling for 671 iterations (other hinges
// crossed zero); splitting all 1920 converged in 41 (12 s). Chosen over holding the corner hinges
// flat by θ_j = 0 constraints: on a flat patch there are about three hinges per vertex but one normal
// displacement, so those rows are linearly dependent and Ipopt's steps were garbage (ks = 6e3: 730
// iterations, the cell drifted 5e4 µm); the split's own variables keep every row independent. And
// over Ipopt on the corner-smoothed twin of the lbfgs continuation, whose 1/w curvature diverged
// Ipopt's steps.
#include <array>
#include <span>
#include <vector>

#include "energy/term.h"
#include "geometry/geometry.h"

namespace rbc::solver {

class SplitHinges {
 public:
  SplitHinges() = default;
  /// Every hinge of g (hinge k is edge k), for the exact-|θ| DIAD term `diad` when it pushes ΔA′
  /// down at g; none when `diad` is null or U′ ≤ 0.
  SplitHinges(const energy::GlobalTerm* diad, const geometry::Geometry& g, double D0);

  int size() const { return size_; }
  /// Whether `t` is the global term whose measure the split hinges change.
  bool splits(const energy::GlobalTerm* t) const { return t && t == diad_ && size_ > 0; }
  /// p_j = max(θ_j, 0), n_j = max(−θ_j, 0) at g: the split of the start.
  void start(const geometry::Geometry& g, double* p, double* n) const;

  /// D0 Σ l_j (p_j + n_j − |θ_j|): what the split changes in ΔA′.
  double measure_change(const geometry::Geometry& g, const double* p, const double* n) const;
  /// Its gradient: added into the coordinates' part gx, and the p, n parts (dp[j] = dn[j] = D0 l_j).
  void measure_change_gradient(const geometry::Geometry& g, const double* p, const double* n, std::span<double> gx,
                               double* dp, double* dn) const;

  /// The rows θ_j(x) − p_j + n_j = 0, kRowEntries entries each: the hinge's four vertices, p_j, n_j.
  static constexpr int kRowEntries = 14;
  void row_pattern(const mesh::TriMesh& m, int first_row, int p_column, int n_column, int* rows, int* cols) const;
  void row_values(const geometry::Geometry& g, double* values) const;
  void row_residuals(const geometry::Geometry& g, const double* p, const double* n, double* out) const;

  /// Turns ∇L of the split problem, with the split's change of ΔA′ already taken out (so that it
  /// carries U′ ∇ΔA′ with sign θ_j), into the exact energy's: takes the rows' μ_j ∇θ_j out and, at
  /// the hinges at the corner (|θ_j| < kCornerAngle), puts (clamp(μ_j, ±b_j) − b_j sign θ_j) ∇θ_j
  /// in, b_j = U′ D0 l_j. Returns those corner hinges. The result's ‖·‖∞ is the subgradient residual.
  std::vector<int> to_exact_residual(const geometry::Geometry& g, std::span<const double> mu, double du,
                                     std::span<double> grad) const;

 private:
  const energy::GlobalTerm* diad_ = nullptr;
  double D0_ = 0;
  int size_ = 0;
};

}  // namespace rbc::solver

#pragma once
// P = Σ_e U″(δ_e) ∇δ_e∇δ_eᵀ (springs, triangles, bending edges) + σI, factorised by a sparse
// Cholesky (sparse_factor.h), plus the global terms (A, V, ΔA, ΔA′) as rank-one updates applied through Woodbury.
// Measured (src/solver/README.md): it takes the condition number at the minimum from ~4e4 to ~4.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <vector>

#include "solver/block_assembly.h"
#include "solver/options.h"
#include "solver/problem.h"
#include "solver/sparse_factor.h"

namespace rbc::solver {

/// PreconditionerKind (options.h):
/// full:   the 3·#V × 3·#V Gauss–Newton matrix (exact; the bending hinges couple 2-rings, so the
///         factor fills to ~1.5 M entries at 2562 vertices, ~0.14 s per factorisation);
/// vertex: its isotropic part K ⊗ I₃, K_ab = trace(block_ab)/3 on the 1-ring (2-ring hinge couplings
///         moved to the diagonal), factorised at #V × #V;
/// hinge:  the same K with each hinge's wing–wing coupling kept in place: the bending's own
///         stencil, at 2.5× the factor entries (src/solver/README.md, "Hinge").
/// auto:   vertex below kHingeFromVertices vertices, hinge from there (measured on the discocyte).
inline constexpr int kHingeFromVertices = 20000;
/// The kind a preconditioner of `kind` takes on a mesh of `vertices` vertices.
PreconditionerKind resolve(PreconditionerKind kind, int vertices);

class Preconditioner {
 public:
  Preconditioner(Problem& problem, double sigma, PreconditionerKind kind = PreconditionerKind::Auto);
  /// The kind in use (auto resolved by the mesh's size).
  PreconditionerKind kind() const { return kind_; }
  /// Assembles and factorises at x. Returns false if the factorisation failed.
  bool rebuild(const std::vector<double>& x);
  /// Whether some vertex is farther than `distance` from where it was at the last rebuild.
  bool moved_beyond(const std::vector<double>& x, double distance) const;
  /// out = P⁻¹ v.
  void apply(const std::vector<double>& v, std::vector<double>& out) const;
  /// OUT = P⁻¹ V for every column at once (the full kind solves them in one pass).
  void apply(const Eigen::MatrixXd& V, Eigen::MatrixXd& out) const;
  /// The lower triangle of B as last assembled (#V square in vertex and hinge mode, 3·#V in full).
  const Eigen::SparseMatrix<double>& matrix() const { return K_; }

 private:
  void solve_base(const std::vector<double>& v, std::vector<double>& out) const;  // B⁻¹ v
  Problem& problem_;
  double sigma_;
  PreconditionerKind kind_;
  BlockAssembly blocks_;             // full: the Gauss–Newton blocks, gathered before compression
  Eigen::SparseMatrix<double> K_;    // lower triangle of B = GN + σI (vertex, hinge: pattern fixed at construction)
  std::vector<double> second_half_;  // vertex, hinge, large meshes: the blocks' second part (rebuild)
  SparseFactor factor_;
  Eigen::MatrixXd U_, Z_;  // global gradients u_k and B⁻¹u_k (columns)
  Eigen::VectorXd w_;      // their weights
  Eigen::MatrixXd small_;  // I + W UᵀZ, factorised below
  Eigen::PartialPivLU<Eigen::MatrixXd> small_lu_;
  std::vector<double> built_at_;  // the x of the last rebuild
  bool ready_ = false;
};

}  // namespace rbc::solver

#pragma once
// The k lowest eigenpairs of a symmetric operator A, matrix-free, by the locally optimal block
// preconditioned conjugate gradient method (Knyazev 2001): each iteration applies A and the
// preconditioner T ≈ A⁻¹ to k vectors and takes the best k-dimensional subspace of span[X, TR, P]
// (Rayleigh–Ritz). The search is confined to the orthogonal complement of given constraint
// vectors (the rigid-body modes, the tangent space of held measures). Robust form: the
// Rayleigh–Ritz basis is orthonormalised through its Gram matrix, dropping directions that became
// dependent, so that no step divides by a vanishing norm.
#include <Eigen/Dense>
#include <functional>

namespace rbc::solver {

struct LobpcgResult {
  Eigen::VectorXd values;     // ascending
  Eigen::MatrixXd vectors;    // unit columns, orthogonal to the constraints
  Eigen::VectorXd residuals;  // ‖A x − λ x‖ per pair
  int iterations = 0;
  bool converged = false;
};

struct LobpcgOptions {
  int max_iterations = 500;
  /// Converged when every ‖A x − λ x‖ ≤ tolerance · max(|λ|, floor) among the wanted pairs.
  double tolerance = 1e-4, floor = 0;
  /// How many of the start's columns are wanted; the others are guards, which speed up the last
  /// wanted pairs when their eigenvalues cluster with the next ones (all of X0 if 0).
  int wanted = 0;
  /// After each iteration's residuals: the iteration, the lowest Ritz value and the largest
  /// wanted residual over its bound (converged at ≤ 1). None if empty.
  std::function<void(int iteration, double lowest, double worst)> progress;
};

/// A and T map the columns of a block to a block of the same size. C: orthonormal constraint
/// columns (may have none). X0: the start (its column count is k).
LobpcgResult lobpcg(const std::function<void(const Eigen::MatrixXd&, Eigen::MatrixXd&)>& A,
                    const std::function<void(const Eigen::MatrixXd&, Eigen::MatrixXd&)>& T, const Eigen::MatrixXd& C,
                    Eigen::MatrixXd X0, const LobpcgOptions& o);

/// Orthonormal columns spanning those of M (dependent ones dropped, relative threshold 1e-10).
Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& M);

}  // namespace rbc::solver

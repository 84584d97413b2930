#pragma once
// A Cholesky factorisation of a sparse symmetric positive definite matrix given by its lower
// triangle, whose pattern is analysed once and refactorised with new values: CHOLMOD
// (SuiteSparse, METIS ordering) when the build found it, Eigen's simplicial LDLᵀ otherwise.
// Measured at 2562 vertices on the full Gauss–Newton matrix (docs/stability.md): CHOLMOD's
// supernodal factor is several times faster, and the gap grows with the mesh.
#include <Eigen/Sparse>
#include <memory>

namespace rbc::solver {

class SparseFactor {
 public:
  /// How the factor is stored. Supernodal: dense blocks (BLAS-3) for the factorisation and the
  /// solves, which pays where the factor fills, as the full Gauss–Newton matrix's does. Compact,
  /// where it stays sparse, as the vertex matrix's 1-ring does: from 10 000 rows factorised in
  /// blocks, then solved from a simplicial copy without the blocks' padding (three columns at a
  /// time on two threads, triangular_solve.h); below, simplicial
  /// throughout (src/solver/README.md). Eigen's fallback is always its simplicial LDLᵀ.
  enum class Storage { Supernodal, Compact };
  /// `block`: K is made of block×block blocks (3 for a matrix over the vertices' x, y, z), and
  /// is ordered on the graph of its blocks.
  explicit SparseFactor(Storage storage = Storage::Supernodal, int block = 1);
  ~SparseFactor();
  /// Factorises K (lower triangle; the pattern of the first call is analysed and kept).
  bool factorize(const Eigen::SparseMatrix<double>& K);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// All columns in one pass over the factor (the supernodal solve then works in BLAS-3).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;
  /// The same into x (resized only when its shape differs: no allocation in a loop).
  void solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const;
  /// x = K⁻¹ b for `width` right-hand sides stored row by row (b[width·i + c]: the vertex
  /// preconditioner's x, y, z of vertex i together, for one vector or up to four), K's order
  /// rows; x likewise. Width 3, 6, 9 or 12.
  void solve_rows(const double* b, double* x, Eigen::Index rows, int width = 3) const;
  /// "cholmod (METIS ordering)" or "eigen simplicial LDLT".
  static const char* backend();

 private:
  void analyse(const Eigen::SparseMatrix<double>& K);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int block_;
};

}  // namespace rbc::solver

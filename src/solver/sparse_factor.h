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
  /// How the factor is stored. Supernodal (dense blocks, BLAS-3) pays where the factor fills, as
  /// the full Gauss–Newton matrix's does; simplicial where it stays sparse, as the vertex
  /// matrix's 1-ring does (src/solver/README.md). Eigen's fallback is always simplicial.
  enum class Storage { Supernodal, Simplicial };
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
  /// "cholmod supernodal" or "eigen simplicial LDLT".
  static const char* backend();
  /// From now on CHOLMOD maps its blocks of 2 MB and more with transparent huge pages (madvise).
  /// A factor's first touch of its fresh memory then costs a fault per 2 MB instead of per 4 kB:
  /// on the benchmark machine a fault costs ~12 µs, and the level-4 stability certificate's
  /// factorisation touched 20 MB of fresh memory (docs/stability.md). Process-wide (SuiteSparse's
  /// allocator hooks): call it before any CHOLMOD object exists, as the command-line tool does
  /// first thing; a program that keeps CHOLMOD objects of its own should not call it.
  static void use_huge_pages();

 private:
  void analyse(const Eigen::SparseMatrix<double>& K);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int block_;
};

}  // namespace rbc::solver

#pragma once
// The solves with a sparse Cholesky factor, x = Pᵀ L⁻ᵀ L⁻¹ P b for the three columns (x, y, z)
// of the vertex preconditioner, on two threads: the factor's elimination tree splits below its
// top separator into two subtrees whose columns touch nothing of each other's, so the forward
// solve runs them side by side (each adding what it owes the separator into a buffer of its
// own, added after both in a fixed order) and the backward solve likewise after the separator.
// The arithmetic is the same for one thread or two, so the result is bit for bit the same.
//
// The columns are taken in supernodes (runs of columns whose patterns nest: column j + 1 is the
// first row below j's diagonal and has the rest of j's rows), each stored as a dense block row
// by row, so that a row below a supernode is read, and its right-hand sides updated, once for all
// the supernode's columns instead of once per column. The right-hand sides come row by row, as
// the preconditioner holds them. The whole apply at level 6 (rbc_bench BM_PreconditionerApply):
// src/solver/README.md.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rbc::solver {

class TriangularSolve {
 public:
  /// The pattern of L (order n, compressed columns p, i, each column's rows sorted with the
  /// diagonal first, as a Cholesky factor's) and the permutation P (row k of P b is b[perm[k]]).
  /// The arrays are the factor's own, not copied: they must outlive this object.
  TriangularSolve(int n, const int* p, const int* i, const int* perm);
  /// L's values (after each factorisation), copied into the supernodes' blocks: the pattern's
  /// value k is x[at[k]], or x[k] without `at` (a factor stored elsewhere is read in place, with
  /// no copy of its own in the pattern's order).
  void set_values(const double* x, const std::uint32_t* at = nullptr);
  /// x = Pᵀ (L Lᵀ)⁻¹ P b for b with `width` columns of n stored row by row (b[width·r + c]: a
  /// vertex's x, y, z together, for one vector or for up to four side by side); x likewise.
  /// Widths 3, 6, 9 and 12; each column's result is the same bits whatever the width, and the
  /// factor is read once for all of them.
  void solve(const double* b, double* x, int width = 3) const;
  /// The first column of the top separator (n when the tree does not split) and of the second
  /// subtree: columns [0, second) and [second, separator) are the two subtrees.
  int separator() const { return separator_; }
  int second() const { return second_; }

 private:
  // Supernodes wider than this are cut: the hinge apply at level 6 took 4.1–4.8 ms with 16, 4.2
  // with 32 or 64 and 6.1 with 4 (two threads), and a wide one's accumulators sit on the stack.
  static constexpr int kWidest = 16;
  struct Node;
  void split();
  void find_supernodes();
  Node node(int s, double* y, int width) const;  // supernode s, its right-hand sides in y
  int nodes() const { return static_cast<int>(start_.size()) - 1; }
  template <int W>
  void solve_width(const double* b, double* x) const;
  template <int W>
  void forward(int begin, int end, double* owed) const;  // supernodes [begin, end)
  template <int W>
  void backward(int begin, int end) const;

  int n_;
  const int *p_, *i_, *perm_;
  std::vector<double> inv_diag_;      // 1/L_jj
  std::vector<int> start_;            // supernode s holds columns [start_[s], start_[s + 1])
  std::vector<std::size_t> offset_;   // where its block begins in block_
  std::vector<double> block_;         // each supernode's rows × columns, row by row (zeros above the diagonal)
  int separator_, second_;            // columns
  int separator_node_, second_node_;  // the supernodes that begin there
  mutable std::vector<double> y_;     // P b, then the solution, `width` per row
  mutable std::vector<double> owed_[2];
};

}  // namespace rbc::solver

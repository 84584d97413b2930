#pragma once
// The Gauss–Newton blocks of a model summed as 3×3 blocks into the lower triangle of the scalar
// 3·#V × 3·#V matrix. Each block is added on arrival to the one entry of its (a, b) pair, found
// along its column's short chain (a hinge couples a vertex with ~12 others, so a column holds ~7
// entries). Storing every block first and sorting them cost ~30 % of the level-4 stability
// certificate, most of it first touches of the ~10 MB store, which on the benchmark machine cost
// ~12 µs a page; summing in place needs the ~1.5 MB of the entries alone. Duplicates are summed in
// the order they arrive and the diagonal shift last, as Eigen's setFromTriplets does, so the
// matrix is the same to the last bit.
#include <Eigen/Sparse>
#include <vector>

#include "energy/term.h"

namespace rbc::solver {

class BlockAssembly final : public energy::BlockSink {
 public:
  explicit BlockAssembly(int vertices);
  /// Room for this many distinct (a, b) pairs.
  void reserve(std::size_t pairs) { entries_.reserve(pairs); }
  /// Block (a, b) with a ≥ b, row-major; only its lower part is kept where a = b.
  void add(int a, int b, const double* m) override;
  /// K = lower triangle of (Σ blocks) + shift·I, compressed; the sums are cleared, their room kept.
  void assemble(double shift, Eigen::SparseMatrix<double>& K);

 private:
  struct Entry {
    int a, next;  // row; the next entry of the same column, or −1
    double m[9];
  };
  void clear();
  int vertices_;
  std::vector<Entry> entries_;  // the first #V are the diagonal blocks, entry b for column b
  std::vector<int> order_;      // assemble's scratch: one column's entries by row
};

}  // namespace rbc::solver

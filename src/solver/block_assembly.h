#pragma once
// The Gauss–Newton blocks of a model gathered as 3×3 blocks and compressed straight into the
// lower triangle of the scalar 3·#V × 3·#V matrix. Emitting nine scalar triplets per block and
// letting Eigen sort them cost ~30 % of the level-4 stability certificate (perf: the triplet
// pushes, their page faults, setFromTriplets); a block is stored once here and placed by a
// counting sort over its column. Duplicate blocks are summed in the order they arrived and the
// diagonal shift last, as setFromTriplets did, so the matrix is the same to the last bit.
#include <Eigen/Sparse>
#include <vector>

#include "energy/term.h"

namespace rbc::solver {

class BlockAssembly final : public energy::BlockSink {
 public:
  explicit BlockAssembly(int vertices) : vertices_(vertices) {}
  /// Room for this many blocks: growing the store by copies cost as much as filling it.
  void reserve(std::size_t blocks) { blocks_.reserve(blocks); }
  /// Block (a, b) with a ≥ b, row-major; only its lower part is kept where a = b.
  void add(int a, int b, const double* m) override;
  /// K = lower triangle of (Σ blocks) + shift·I, compressed; the blocks are cleared, their room kept.
  void assemble(double shift, Eigen::SparseMatrix<double>& K);

 private:
  struct Block {
    int a, b;
    double m[9];
  };
  int vertices_;
  std::vector<Block> blocks_;
};

}  // namespace rbc::solver

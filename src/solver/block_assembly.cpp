#include "solver/block_assembly.h"

#include <algorithm>
#include <numeric>

namespace rbc::solver {

void BlockAssembly::add(int a, int b, const double* m) {
  Block& k = blocks_.emplace_back();
  k.a = a;
  k.b = b;
  std::copy(m, m + 9, k.m);
}

void BlockAssembly::assemble(double shift, Eigen::SparseMatrix<double>& K) {
  const int nv = vertices_;
  // The blocks of each block column, in arrival order (a counting sort), then by row, stably.
  std::vector<int> begin(nv + 1, 0);
  for (const Block& k : blocks_) ++begin[k.b + 1];
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  std::vector<int> order(blocks_.size());
  {
    std::vector<int> next(begin.begin(), begin.end() - 1);
    for (int i = 0; i < static_cast<int>(blocks_.size()); ++i) order[next[blocks_[i].b]++] = i;
  }
  // Sum the duplicates: one block per (a, b), the diagonal one first in each column (always there:
  // it carries the shift).
  std::vector<Block> merged;
  merged.reserve(blocks_.size() / 2 + nv);
  std::vector<int> column(nv + 1, 0);
  for (int b = 0; b < nv; ++b) {
    const auto first = order.begin() + begin[b], last = order.begin() + begin[b + 1];
    std::stable_sort(first, last, [this](int i, int j) { return blocks_[i].a < blocks_[j].a; });
    column[b] = static_cast<int>(merged.size());
    merged.push_back(Block{b, b, {}});
    for (auto it = first; it != last; ++it) {
      const Block& k = blocks_[*it];
      if (k.a != merged.back().a) merged.push_back(Block{k.a, b, {}});
      for (int e = 0; e < 9; ++e) merged.back().m[e] += k.m[e];
    }
    Block& d = merged[column[b]];
    for (int i = 0; i < 3; ++i) d.m[4 * i] += shift;
  }
  column[nv] = static_cast<int>(merged.size());
  blocks_.clear();

  // Scalar column 3b + j holds rows 3b + j … 3b + 2 of the diagonal block, then three rows of each
  // block below it.
  const int n = 3 * nv;
  K.resize(n, n);
  int nnz = 0;
  for (int b = 0; b < nv; ++b) nnz += 6 + 9 * (column[b + 1] - column[b] - 1);
  K.resizeNonZeros(nnz);
  int* outer = K.outerIndexPtr();
  int* inner = K.innerIndexPtr();
  double* value = K.valuePtr();
  int p = 0;
  for (int b = 0; b < nv; ++b) {
    for (int j = 0; j < 3; ++j) {
      outer[3 * b + j] = p;
      for (int c = column[b]; c < column[b + 1]; ++c) {
        const Block& k = merged[c];
        for (int i = k.a == b ? j : 0; i < 3; ++i) {
          inner[p] = 3 * k.a + i;
          value[p++] = k.m[3 * i + j];
        }
      }
    }
  }
  outer[n] = p;
}

}  // namespace rbc::solver

#include "solver/block_assembly.h"

#include <algorithm>

namespace rbc::solver {

BlockAssembly::BlockAssembly(int vertices) : vertices_(vertices) {
  clear();
}

void BlockAssembly::clear() {
  entries_.resize(vertices_);
  for (int b = 0; b < vertices_; ++b) entries_[b] = Entry{b, -1, {}};
}

void BlockAssembly::add(int a, int b, const double* m) {
  int i = b;  // the diagonal entry heads column b's chain
  while (entries_[i].a != a && entries_[i].next >= 0) i = entries_[i].next;
  if (entries_[i].a != a) {
    // New entries go right after the head, so the chain is not in row order; assemble sorts it.
    i = static_cast<int>(entries_.size());
    entries_.push_back(Entry{a, entries_[b].next, {}});
    entries_[b].next = i;
  }
  double* sum = entries_[i].m;
  for (int k = 0; k < 9; ++k) sum[k] += m[k];
}

void BlockAssembly::assemble(double shift, Eigen::SparseMatrix<double>& K) {
  const int nv = vertices_, n = 3 * nv;
  const int off_diagonal = static_cast<int>(entries_.size()) - nv;
  K.resize(n, n);
  K.resizeNonZeros(6 * nv + 9 * off_diagonal);
  int* outer = K.outerIndexPtr();
  int* inner = K.innerIndexPtr();
  double* value = K.valuePtr();
  int p = 0;
  for (int b = 0; b < nv; ++b) {
    for (int i = 0; i < 3; ++i) entries_[b].m[4 * i] += shift;
    order_.clear();
    for (int i = entries_[b].next; i >= 0; i = entries_[i].next) order_.push_back(i);
    std::sort(order_.begin(), order_.end(), [this](int i, int j) { return entries_[i].a < entries_[j].a; });
    // Scalar column 3b + j holds rows 3b + j … 3b + 2 of the diagonal block, then three rows of
    // each block below it.
    for (int j = 0; j < 3; ++j) {
      outer[3 * b + j] = p;
      for (int i = j; i < 3; ++i) {
        inner[p] = 3 * b + i;
        value[p++] = entries_[b].m[3 * i + j];
      }
      for (int e : order_) {
        const Entry& k = entries_[e];
        for (int i = 0; i < 3; ++i) {
          inner[p] = 3 * k.a + i;
          value[p++] = k.m[3 * i + j];
        }
      }
    }
  }
  outer[n] = p;
  clear();
}

}  // namespace rbc::solver

#include "solver/factor_pattern.h"

#include <algorithm>

namespace rbc::solver {

// Row k of L has a nonzero in column j < k exactly where j lies on a path of the elimination tree
// from a nonzero A(k, c), c < k, up towards k (the row subtree): so the tree comes first (Liu's
// algorithm, with path compression through `ancestor`), then each row's subtree is walked twice,
// once to count the columns' entries and once to place them. Rows reach every column in
// increasing order, so the columns come out sorted.
FactorPattern factor_pattern(int n, const int* p, const int* i, const int* perm) {
  std::vector<int> inverse(n);
  for (int k = 0; k < n; ++k) inverse[perm[k]] = k;
  // The permuted matrix's strict upper triangle by columns: column k lists the c < k with A(k, c) ≠ 0.
  std::vector<int> up_p(n + 1, 0), up_i;
  for (int c = 0; c < n; ++c)
    for (int k = p[c]; k < p[c + 1]; ++k)
      if (i[k] != c) ++up_p[std::max(inverse[i[k]], inverse[c]) + 1];
  for (int k = 0; k < n; ++k) up_p[k + 1] += up_p[k];
  up_i.resize(up_p[n]);
  std::vector<int> next(up_p.begin(), up_p.end() - 1);
  for (int c = 0; c < n; ++c)
    for (int k = p[c]; k < p[c + 1]; ++k)
      if (i[k] != c) {
        const int a = inverse[i[k]], b = inverse[c];
        up_i[next[std::max(a, b)]++] = std::min(a, b);
      }
  FactorPattern f;
  f.parent.assign(n, -1);
  std::vector<int> ancestor(n, -1);
  for (int k = 0; k < n; ++k)
    for (int q = up_p[k]; q < up_p[k + 1]; ++q)
      for (int j = up_i[q]; j != -1 && j < k;) {
        const int up = ancestor[j];
        ancestor[j] = k;
        if (up == -1) f.parent[j] = k;
        j = up;
      }
  std::vector<int> mark(n, -1);
  auto each_entry_of_row = [&](int k, auto&& visit) {
    mark[k] = k;
    for (int q = up_p[k]; q < up_p[k + 1]; ++q)
      for (int j = up_i[q]; mark[j] != k; j = f.parent[j]) {
        mark[j] = k;
        visit(j);
      }
  };
  f.p.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) {
    ++f.p[k + 1];  // the diagonal
    each_entry_of_row(k, [&](int j) { ++f.p[j + 1]; });
  }
  for (int k = 0; k < n; ++k) f.p[k + 1] += f.p[k];
  f.i.resize(f.p[n]);
  std::fill(mark.begin(), mark.end(), -1);
  next.assign(f.p.begin(), f.p.end() - 1);
  for (int k = 0; k < n; ++k) {
    f.i[next[k]++] = k;  // before any row below it: each column's rows come in increasing k
    each_entry_of_row(k, [&](int j) { f.i[next[j]++] = k; });
  }
  return f;
}

}  // namespace rbc::solver

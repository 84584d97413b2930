#include "solver/triangular_solve.h"

#include <algorithm>
#include <cstdlib>

#include "util/parallel.h"

namespace rbc::solver {

// The elimination tree of a Cholesky factor: the parent of column j is the first row below its
// diagonal. In a postordered tree every subtree is a contiguous range of columns ending at its
// root. The top separator is the chain of single-child columns from the root down; the column
// where it branches has children whose subtrees are cut into two groups of about equal entries.
TriangularSolve::TriangularSolve(int n, const int* p, const int* i, const int* perm)
    : n_(n),
      p_(p, p + n + 1),
      i_(i, i + p[n]),
      perm_(perm, perm + n),
      value_(p[n]),
      inv_diag_(n),
      separator_(n),
      second_(n),
      y_(3 * static_cast<std::size_t>(n)) {
  std::vector<int> children(n, 0), first(n);  // first: the lowest column of each subtree
  for (int j = 0; j < n; ++j) first[j] = j;
  for (int j = 0; j < n; ++j)
    if (p[j + 1] - p[j] > 1) {
      const int parent = i[p[j] + 1];
      ++children[parent];
      first[parent] = std::min(first[parent], first[j]);
    }
  int top = n - 1;  // walk down the separator
  while (top > 0 && children[top] == 1) --top;
  if (children[top] < 2 || first[top] != 0) return;  // no split, or a forest: solve serially
  // The children of `top` are the roots whose parent it is, each ending where the one after it
  // begins; cut at the boundary between two of them that halves the entries below `top`.
  const long long total = p[top] - p[0];
  int cut = 0;
  long long best = total;
  for (int j = top - 1; j >= 0; j = first[j] - 1)
    if (const long long imbalance = std::llabs(2 * (p[first[j]] - p[0]) - total); first[j] > 0 && imbalance < best)
      best = imbalance, cut = first[j];
  if (cut == 0) return;
  // Only a postordered tree has its subtrees contiguous: check that no column of one half
  // reaches a row of the other before relying on it.
  for (int j = 0; j < top; ++j)
    for (int k = p[j] + 1; k < p[j + 1]; ++k)
      if (i[k] < top && (j < cut) != (i[k] < cut)) return;
  separator_ = top, second_ = cut;
  for (auto& owed : owed_) owed.resize(3 * static_cast<std::size_t>(n - top));
}

void TriangularSolve::set_values(const double* x) {
  for (int j = 0; j < n_; ++j) {
    inv_diag_[j] = 1.0 / x[p_[j]];
    for (int k = p_[j] + 1; k < p_[j + 1]; ++k) value_[k] = x[k];
  }
}

// L y = y over the columns [begin, end): what they owe rows at or past the separator goes into
// `owed` (three per row) when given, else straight into y.
void TriangularSolve::forward(int begin, int end, double* owed) const {
  double* y = y_.data();
  const int split = owed ? separator_ : n_;
  for (int j = begin; j < end; ++j) {
    const double d = inv_diag_[j];
    const double y0 = y[3 * j] * d, y1 = y[3 * j + 1] * d, y2 = y[3 * j + 2] * d;
    y[3 * j] = y0, y[3 * j + 1] = y1, y[3 * j + 2] = y2;
    for (int k = p_[j] + 1; k < p_[j + 1]; ++k) {
      const double l = value_[k];
      const int r = i_[k];
      double* to = r < split ? &y[3 * r] : &owed[3 * (r - separator_)];
      to[0] -= l * y0, to[1] -= l * y1, to[2] -= l * y2;
    }
  }
}

// Lᵀ x = y over the columns [begin, end), from the last: each reads only rows below it.
void TriangularSolve::backward(int begin, int end) const {
  double* y = y_.data();
  for (int j = end - 1; j >= begin; --j) {
    double s0 = y[3 * j], s1 = y[3 * j + 1], s2 = y[3 * j + 2];
    for (int k = p_[j] + 1; k < p_[j + 1]; ++k) {
      const double l = value_[k];
      const double* from = &y[3 * i_[k]];
      s0 -= l * from[0], s1 -= l * from[1], s2 -= l * from[2];
    }
    const double d = inv_diag_[j];
    y[3 * j] = s0 * d, y[3 * j + 1] = s1 * d, y[3 * j + 2] = s2 * d;
  }
}

void TriangularSolve::solve(const double* b, double* x) const {
  const int n = n_;
  double* y = y_.data();
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) y[3 * k + c] = b[perm_[k] + c * n];
  const bool split = separator_ < n;
  if (split) {
    const bool on = parallel::free_threads() > 1;
    parallel::for_each(2, on, [&](int half) {
      std::vector<double>& owed = owed_[half];
      std::fill(owed.begin(), owed.end(), 0.0);
      forward(half ? second_ : 0, half ? separator_ : second_, owed.data());
    });
    for (std::size_t r = 0; r < owed_[0].size(); ++r) {
      double& to = y[3 * static_cast<std::size_t>(separator_) + r];
      to = (to + owed_[0][r]) + owed_[1][r];
    }
    forward(separator_, n, nullptr);
    backward(separator_, n);
    parallel::for_each(2, on, [&](int half) { backward(half ? second_ : 0, half ? separator_ : second_); });
  } else {
    forward(0, n, nullptr);
    backward(0, n);
  }
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) x[perm_[k] + c * n] = y[3 * k + c];
}

}  // namespace rbc::solver

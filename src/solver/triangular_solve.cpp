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
    : n_(n), p_(p), i_(i), perm_(perm), inv_diag_(n), separator_(n), second_(n), y_(3 * static_cast<std::size_t>(n)) {
  find_pairs();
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
  pair_[cut - 1] = pair_[top - 1] = 0;  // no pair across the halves or into the separator
}

// Column j pairs with j + 1 when j + 1 is its first row below the diagonal and the rest of
// their patterns agree: a two-column supernode, whose rows below both are read once for both.
void TriangularSolve::find_pairs() {
  pair_.assign(n_, 0);
  for (int j = 0; j + 1 < n_; ++j) {
    const int a = p_[j], b = p_[j + 1], len = p_[j + 2] - b - 1;
    if (b - a != len + 2 || i_[a + 1] != j + 1 || !std::equal(&i_[a + 2], &i_[a + 2] + len, &i_[b + 1])) continue;
    pair_[j] = 1;
    ++j;
  }
}

void TriangularSolve::set_values(const double* x) {
  value_ = x;
  for (int j = 0; j < n_; ++j) inv_diag_[j] = 1.0 / x[p_[j]];
}

// L y = y over the columns [begin, end): what they owe rows at or past the separator goes into
// `owed` (three per row) when given, else straight into y.
void TriangularSolve::forward(int begin, int end, double* owed) const {
  double* y = y_.data();
  const int split = owed ? separator_ : n_;
  auto target = [&](int r) { return r < split ? &y[3 * r] : &owed[3 * (r - separator_)]; };
  for (int j = begin; j < end; ++j) {
    double* yj = &y[3 * j];
    const double d = inv_diag_[j], a0 = yj[0] * d, a1 = yj[1] * d, a2 = yj[2] * d;
    yj[0] = a0, yj[1] = a1, yj[2] = a2;
    if (!pair_[j]) {
      for (int k = p_[j] + 1; k < p_[j + 1]; ++k) {
        const double l = value_[k];
        double* to = target(i_[k]);
        to[0] -= l * a0, to[1] -= l * a1, to[2] -= l * a2;
      }
      continue;
    }
    const double c = value_[p_[j] + 1], e = inv_diag_[j + 1];
    const double b0 = (yj[3] - c * a0) * e, b1 = (yj[4] - c * a1) * e, b2 = (yj[5] - c * a2) * e;
    yj[3] = b0, yj[4] = b1, yj[5] = b2;
    const int from_a = p_[j] + 2, from_b = p_[j + 1] + 1, len = p_[j + 2] - from_b;
    for (int t = 0; t < len; ++t) {
      const double la = value_[from_a + t], lb = value_[from_b + t];
      double* to = target(i_[from_b + t]);
      to[0] -= la * a0 + lb * b0, to[1] -= la * a1 + lb * b1, to[2] -= la * a2 + lb * b2;
    }
    ++j;
  }
}

// Lᵀ x = y over the columns [begin, end), from the last: each reads only rows below it. A pair
// ends at its second column, so going down a pair is met there first.
void TriangularSolve::backward(int begin, int end) const {
  double* y = y_.data();
  for (int j = end - 1; j >= begin; --j) {
    if (j > begin && pair_[j - 1]) {
      const int from_a = p_[j - 1] + 2, from_b = p_[j] + 1, len = p_[j + 1] - from_b;
      double a0 = y[3 * j - 3], a1 = y[3 * j - 2], a2 = y[3 * j - 1];
      double b0 = y[3 * j], b1 = y[3 * j + 1], b2 = y[3 * j + 2];
      for (int t = 0; t < len; ++t) {
        const double la = value_[from_a + t], lb = value_[from_b + t];
        const double* x = &y[3 * i_[from_b + t]];
        a0 -= la * x[0], a1 -= la * x[1], a2 -= la * x[2];
        b0 -= lb * x[0], b1 -= lb * x[1], b2 -= lb * x[2];
      }
      const double e = inv_diag_[j], c = value_[p_[j - 1] + 1], d = inv_diag_[j - 1];
      b0 *= e, b1 *= e, b2 *= e;
      y[3 * j] = b0, y[3 * j + 1] = b1, y[3 * j + 2] = b2;
      y[3 * j - 3] = (a0 - c * b0) * d, y[3 * j - 2] = (a1 - c * b1) * d, y[3 * j - 1] = (a2 - c * b2) * d;
      --j;
      continue;
    }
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
    for (int c = 0; c < 3; ++c) y[3 * k + c] = b[3 * perm_[k] + c];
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
    for (int c = 0; c < 3; ++c) x[3 * perm_[k] + c] = y[3 * k + c];
}

}  // namespace rbc::solver

#include "solver/triangular_solve.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "util/parallel.h"

namespace rbc::solver {

// The elimination tree of a Cholesky factor: the parent of column j is the first row below its
// diagonal. In a postordered tree every subtree is a contiguous range of columns ending at its
// root. The top separator is the chain of single-child columns from the root down; the column
// where it branches has children whose subtrees are cut into two groups of about equal entries.
TriangularSolve::TriangularSolve(int n, const int* p, const int* i, const int* perm)
    : n_(n), p_(p), i_(i), perm_(perm), inv_diag_(n), separator_(n), second_(n) {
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

// L y = y over the columns [begin, end) for W right-hand sides (y row by row, W per row): what
// they owe rows at or past the separator goes into `owed` (W per row) when given, else straight
// into y. Each right-hand side's arithmetic is the same for every W.
template <int W>
void TriangularSolve::forward(int begin, int end, double* owed) const {
  double* y = y_.data();
  const int split = owed ? separator_ : n_;
  auto target = [&](int r) { return r < split ? &y[W * r] : &owed[W * (r - separator_)]; };
  for (int j = begin; j < end; ++j) {
    double* yj = &y[W * j];
    const double d = inv_diag_[j];
    double a[W];
    for (int c = 0; c < W; ++c) a[c] = yj[c] * d, yj[c] = a[c];
    if (!pair_[j]) {
      for (int k = p_[j] + 1; k < p_[j + 1]; ++k) {
        const double l = value_[k];
        double* to = target(i_[k]);
        for (int c = 0; c < W; ++c) to[c] -= l * a[c];
      }
      continue;
    }
    const double e = value_[p_[j] + 1], f = inv_diag_[j + 1];
    double b[W];
    for (int c = 0; c < W; ++c) b[c] = (yj[W + c] - e * a[c]) * f, yj[W + c] = b[c];
    const int from_a = p_[j] + 2, from_b = p_[j + 1] + 1, len = p_[j + 2] - from_b;
    for (int t = 0; t < len; ++t) {
      const double la = value_[from_a + t], lb = value_[from_b + t];
      double* to = target(i_[from_b + t]);
      for (int c = 0; c < W; ++c) to[c] -= la * a[c] + lb * b[c];
    }
    ++j;
  }
}

// Lᵀ x = y over the columns [begin, end), from the last: each reads only rows below it. A pair
// ends at its second column, so going down a pair is met there first.
template <int W>
void TriangularSolve::backward(int begin, int end) const {
  double* y = y_.data();
  for (int j = end - 1; j >= begin; --j) {
    if (j > begin && pair_[j - 1]) {
      const int from_a = p_[j - 1] + 2, from_b = p_[j] + 1, len = p_[j + 1] - from_b;
      double a[W], b[W];
      for (int c = 0; c < W; ++c) a[c] = y[W * (j - 1) + c], b[c] = y[W * j + c];
      for (int t = 0; t < len; ++t) {
        const double la = value_[from_a + t], lb = value_[from_b + t];
        const double* x = &y[W * i_[from_b + t]];
        // Each statement a loop of its own over the lanes: so grouped, the compiler keeps a's and
        // b's lanes in vector registers (one loop for both made the width-3 apply 5 % slower).
        for (int c = 0; c < W; ++c) a[c] -= la * x[c];
        for (int c = 0; c < W; ++c) b[c] -= lb * x[c];
      }
      const double e = inv_diag_[j], g = value_[p_[j - 1] + 1], d = inv_diag_[j - 1];
      for (int c = 0; c < W; ++c) b[c] *= e;
      for (int c = 0; c < W; ++c) y[W * j + c] = b[c];
      for (int c = 0; c < W; ++c) y[W * (j - 1) + c] = (a[c] - g * b[c]) * d;
      --j;
      continue;
    }
    double s[W];
    for (int c = 0; c < W; ++c) s[c] = y[W * j + c];
    for (int k = p_[j] + 1; k < p_[j + 1]; ++k) {
      const double l = value_[k];
      const double* from = &y[W * i_[k]];
      for (int c = 0; c < W; ++c) s[c] -= l * from[c];
    }
    const double d = inv_diag_[j];
    for (int c = 0; c < W; ++c) y[W * j + c] = s[c] * d;
  }
}

template <int W>
void TriangularSolve::solve_width(const double* b, double* x) const {
  const int n = n_;
  y_.resize(W * static_cast<std::size_t>(n));
  double* y = y_.data();
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < W; ++c) y[W * k + c] = b[W * perm_[k] + c];
  const bool split = separator_ < n;
  if (split) {
    const bool on = parallel::free_threads() > 1;
    parallel::for_each(2, on, [&](int half) {
      std::vector<double>& owed = owed_[half];
      owed.assign(W * static_cast<std::size_t>(n - separator_), 0.0);
      forward<W>(half ? second_ : 0, half ? separator_ : second_, owed.data());
    });
    for (std::size_t r = 0; r < owed_[0].size(); ++r) {
      double& to = y[W * static_cast<std::size_t>(separator_) + r];
      to = (to + owed_[0][r]) + owed_[1][r];
    }
    forward<W>(separator_, n, nullptr);
    backward<W>(separator_, n);
    parallel::for_each(2, on, [&](int half) { backward<W>(half ? second_ : 0, half ? separator_ : second_); });
  } else {
    forward<W>(0, n, nullptr);
    backward<W>(0, n);
  }
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < W; ++c) x[W * perm_[k] + c] = y[W * k + c];
}

void TriangularSolve::solve(const double* b, double* x, int width) const {
  switch (width) {
    case 3:
      return solve_width<3>(b, x);
    case 6:
      return solve_width<6>(b, x);
    case 9:
      return solve_width<9>(b, x);
    case 12:
      return solve_width<12>(b, x);
    default:
      throw std::invalid_argument("TriangularSolve::solve: width " + std::to_string(width) + " is not 3, 6, 9 or 12");
  }
}

}  // namespace rbc::solver

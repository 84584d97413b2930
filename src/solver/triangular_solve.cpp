#include "solver/triangular_solve.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "util/parallel.h"

namespace rbc::solver {
namespace {

// A row's columns in SIMD lanes, as many as the build's vectors hold (RBC_SIMD: this file is
// compiled with the geometry's options), at any 8-byte aligned address.
#if defined(__AVX512F__)
constexpr int kLanes = 8;
#elif defined(__AVX2__)
constexpr int kLanes = 4;
#else
constexpr int kLanes = 2;
#endif
using Row = double __attribute__((vector_size(8 * kLanes), aligned(8), may_alias));

}  // namespace

// The elimination tree of a Cholesky factor: the parent of column j is the first row below its
// diagonal. In a postordered tree every subtree is a contiguous range of columns ending at its
// root. The top separator is the chain of single-child columns from the root down; the column
// where it branches has children whose subtrees are cut into two groups of about equal entries.
TriangularSolve::TriangularSolve(int n, const int* p, const int* i, const int* perm)
    : n_(n), p_(p), i_(i), perm_(perm), inv_diag_(n), separator_(n), second_(n) {
  split();
  find_supernodes();
}

void TriangularSolve::split() {
  const int n = n_;
  const int *p = p_, *i = i_;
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
}

// Fundamental supernodes: column j + 1 joins j's supernode when it is j's first row below the
// diagonal and the rest of their patterns agree. None spans the halves' or the separator's
// boundary, and none is wider than kWidest columns, so that a supernode's right-hand sides fit
// in the registers' neighbourhood (its accumulators are kWidest × W doubles on the stack).
void TriangularSolve::find_supernodes() {
  start_.assign(1, 0);
  offset_.assign(1, 0);
  second_node_ = separator_node_ = -1;
  for (int j = 0; j < n_;) {
    if (j == second_) second_node_ = nodes();
    if (j == separator_) separator_node_ = nodes();
    int k = 1;
    for (; k < kWidest && j + k < n_ && j + k != second_ && j + k != separator_; ++k) {
      const int q = j + k - 1, a = p_[q], b = p_[q + 1], len = p_[q + 2] - b - 1;
      if (b - a != len + 2 || i_[a + 1] != q + 1 || !std::equal(&i_[a + 2], &i_[a + 2] + len, &i_[b + 1])) break;
    }
    const std::size_t rows = static_cast<std::size_t>(p_[j + 1] - p_[j]);
    offset_.push_back(offset_.back() + rows * static_cast<std::size_t>(k));
    start_.push_back(j += k);
  }
  if (second_node_ < 0) second_node_ = nodes();
  if (separator_node_ < 0) separator_node_ = nodes();
  block_.assign(offset_.back() + kLanes, 0.0);  // the padding: gather_wide reads a vector from the last row
}

// Column c0 + q of a supernode holds rows R[q…] of the first column's row list R.
void TriangularSolve::set_values(const double* x, const std::uint32_t* at) {
  const auto value = [=](int k) { return at ? x[at[k]] : x[k]; };
  for (int j = 0; j < n_; ++j) inv_diag_[j] = 1.0 / value(p_[j]);
  for (int s = 0; s < nodes(); ++s) {
    const int c0 = start_[s], k = start_[s + 1] - c0, rows = p_[c0 + 1] - p_[c0];
    double* block = block_.data() + offset_[s];
    for (int q = 0; q < k; ++q) {
      const int column = p_[c0 + q];
      for (int t = q; t < rows; ++t) block[static_cast<std::size_t>(t) * k + q] = value(column + t - q);
    }
  }
}

// One supernode: its block L row by row, its first column's row list R, its `rows` rows and k
// columns, and its own rows' right-hand sides at a. The kernels below take it with K = k as a
// constant where they are specialised (K = 0: k known only at run time, up to kWidest): a fixed K
// lets the compiler keep the supernode's right-hand sides in registers, which the narrow
// supernodes, most of them, need.
struct TriangularSolve::Node {
  const double* L;
  const int* R;
  int rows, k;
  const double* inv_diag;  // its columns'
  double* a;
};

TriangularSolve::Node TriangularSolve::node(int s, double* y, int width) const {
  const int c0 = start_[s];
  return Node{block_.data() + offset_[s], i_ + p_[c0],           p_[c0 + 1] - p_[c0],
              start_[s + 1] - c0,         inv_diag_.data() + c0, y + static_cast<std::size_t>(width) * c0};
}

namespace {

// f(C) with C = count as a constant, for counts 1 to Most.
template <int Most, class F, int... Cs>
void with_count(int count, F&& f, std::integer_sequence<int, Cs...>) {
  ((count == Cs + 1 ? (f(std::integral_constant<int, Cs + 1>{}), true) : false) || ...);
}
template <int Most, class F>
void with_count(int count, F&& f) {
  with_count<Most>(count, f, std::make_integer_sequence<int, Most>{});
}

// f(K) with K the supernode width k as a constant where a kernel is specialised for it (1–4),
// else 0.
template <class F>
void with_width(int k, F&& f) {
  if (k <= 4)
    with_count<4>(k, f);
  else
    f(std::integral_constant<int, 0>{});
}

// L y = y: solve the supernode's triangle in place, then subtract from every row below it.
template <int W, int K, class Node, class Target>
void forward_node(const Node& n, Target target) {
  const int k = K ? K : n.k;
  double* a = n.a;
  for (int q = 0; q < k; ++q) {
    const double* l = n.L + static_cast<std::size_t>(q) * k;
    for (int t = 0; t < q; ++t)
      for (int c = 0; c < W; ++c) a[W * q + c] -= l[t] * a[W * t + c];
    for (int c = 0; c < W; ++c) a[W * q + c] *= n.inv_diag[q];
  }
  int t = k;
  if constexpr (K == 0) {
    // A wide supernode's rows four at a time: each row's sum is one chain of additions, and four
    // independent chains keep the adder busy (the order within each sum is the same).
    for (; t + 4 <= n.rows; t += 4) {
      const double* l = n.L + static_cast<std::size_t>(t) * k;
      double sum[4][W] = {};
      for (int q = 0; q < k; ++q)
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < W; ++c) sum[r][c] += l[r * k + q] * a[W * q + c];
      for (int r = 0; r < 4; ++r) {
        double* to = target(n.R[t + r]);
        for (int c = 0; c < W; ++c) to[c] -= sum[r][c];
      }
    }
  }
  for (; t < n.rows; ++t) {
    const double* l = n.L + static_cast<std::size_t>(t) * k;
    double sum[W] = {};
    for (int q = 0; q < k; ++q)
      for (int c = 0; c < W; ++c) sum[c] += l[q] * a[W * q + c];
    double* to = target(n.R[t]);
    for (int c = 0; c < W; ++c) to[c] -= sum[c];
  }
}

// Lᵀ x = y below a wide supernode: for each row, its k entries update the k columns'
// accumulators in Chunks vectors per right-hand side (s[j][c], lane i: column kLanes·j + i), each
// still taking its rows' subtractions in row order, so the bits are those of the scalar loop. The
// last vector of a row reads past its k entries into the next row (or the block's padding at the
// end): those lanes are never stored. With four columns at a time in scalar registers (the loop
// before) the hinge apply at level 6 took 9.4 ms on one thread, with eight lanes 7.5.
template <int W, int Chunks, class Node>
void gather_wide(const Node& n, const double* y, double* acc) {
  const int k = n.k;
  Row s[Chunks][W] = {};
  for (int q = 0; q < k; ++q)
    for (int c = 0; c < W; ++c) s[q / kLanes][c][q % kLanes] = acc[W * q + c];
  for (int t = k; t < n.rows; ++t) {
    const double* l = n.L + static_cast<std::size_t>(t) * k;
    const double* x = &y[W * n.R[t]];
    for (int j = 0; j < Chunks; ++j) {
      const Row lj = *reinterpret_cast<const Row*>(l + kLanes * j);
      for (int c = 0; c < W; ++c) s[j][c] -= lj * x[c];
    }
  }
  for (int q = 0; q < k; ++q)
    for (int c = 0; c < W; ++c) acc[W * q + c] = s[q / kLanes][c][q % kLanes];
}

// Lᵀ x = y: gather from every row below the supernode, then solve its triangle backwards.
template <int W, int K, int Widest, class Node>
void backward_node(const Node& n, const double* y) {
  const int k = K ? K : n.k;
  double acc[(K ? K : Widest) * W];
  double* a = n.a;
  for (int q = 0; q < k; ++q)
    for (int c = 0; c < W; ++c) acc[W * q + c] = a[W * q + c];
  if constexpr (K == 0) {
    with_count<(Widest + kLanes - 1) / kLanes>((k + kLanes - 1) / kLanes,
                                               [&](auto C) { gather_wide<W, decltype(C)::value>(n, y, acc); });
  } else {
    for (int t = k; t < n.rows; ++t) {
      const double* l = n.L + static_cast<std::size_t>(t) * k;
      const double* x = &y[W * n.R[t]];
      // Each column's update a loop of its own over the lanes: so written, the compiler keeps
      // the lanes of a narrow supernode's columns in vector registers.
      for (int q = 0; q < k; ++q)
        for (int c = 0; c < W; ++c) acc[W * q + c] -= l[q] * x[c];
    }
  }
  for (int q = k - 1; q >= 0; --q) {
    for (int t = q + 1; t < k; ++t) {
      const double l = n.L[static_cast<std::size_t>(t) * k + q];
      for (int c = 0; c < W; ++c) acc[W * q + c] -= l * a[W * t + c];
    }
    for (int c = 0; c < W; ++c) a[W * q + c] = acc[W * q + c] * n.inv_diag[q];
  }
}

}  // namespace

// L y = y over the supernodes [begin, end) for W right-hand sides (y row by row, W per row):
// what they owe rows at or past the separator goes into `owed` (W per row) when given, else
// straight into y. Each right-hand side's arithmetic is the same for every W.
template <int W>
void TriangularSolve::forward(int begin, int end, double* owed) const {
  double* y = y_.data();
  const int split = owed ? separator_ : n_, separator = separator_;
  auto target = [=](int r) { return r < split ? &y[W * r] : &owed[W * (r - separator)]; };
  for (int s = begin; s < end; ++s) {
    const Node n = node(s, y, W);
    with_width(n.k, [&](auto K) { forward_node<W, decltype(K)::value>(n, target); });
  }
}

// Lᵀ x = y over the supernodes [begin, end), from the last: each reads only rows below it.
template <int W>
void TriangularSolve::backward(int begin, int end) const {
  double* y = y_.data();
  for (int s = end - 1; s >= begin; --s) {
    const Node n = node(s, y, W);
    with_width(n.k, [&](auto K) { backward_node<W, decltype(K)::value, kWidest>(n, y); });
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
      forward<W>(half ? second_node_ : 0, half ? separator_node_ : second_node_, owed.data());
    });
    for (std::size_t r = 0; r < owed_[0].size(); ++r) {
      double& to = y[W * static_cast<std::size_t>(separator_) + r];
      to = (to + owed_[0][r]) + owed_[1][r];
    }
    forward<W>(separator_node_, nodes(), nullptr);
    backward<W>(separator_node_, nodes());
    parallel::for_each(2, on,
                       [&](int half) { backward<W>(half ? second_node_ : 0, half ? separator_node_ : second_node_); });
  } else {
    forward<W>(0, nodes(), nullptr);
    backward<W>(0, nodes());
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

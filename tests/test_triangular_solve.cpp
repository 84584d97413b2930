// The two-thread solves with a Cholesky factor (solver/triangular_solve.h): on a grid ordered by
// one nested dissection by hand, so that the split is known, and on a chain, whose tree does not
// split. Each solve is checked against a dense solve of the matrix it factorises.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/triangular_solve.h"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

using namespace rbc;
using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // the solve's layout

// The shifted Laplacian of a w × h grid (natural numbering, row by row): SPD.
Eigen::MatrixXd grid_matrix(int w, int h) {
  const int n = w * h;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  auto link = [&](int a, int b) { A(a, b) -= 1, A(b, a) -= 1, A(a, a) += 1, A(b, b) += 1; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      A(w * y + x, w * y + x) += 0.1 + 0.01 * x;
      if (x + 1 < w) link(w * y + x, w * y + x + 1);
      if (y + 1 < h) link(w * y + x, w * (y + 1) + x);
    }
  return A;
}

// L of A(perm, perm) in compressed columns, its structural zeros (exact zeros of the dense
// Cholesky: the halves that the separator parts) dropped.
struct Factor {
  std::vector<int> p{0}, i;
  std::vector<double> x;
};
Factor factor_of(const Eigen::MatrixXd& A, const std::vector<int>& perm) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd B(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) B(r, c) = A(perm[r], perm[c]);
  const Eigen::MatrixXd L = B.llt().matrixL();
  Factor f;
  for (int c = 0; c < n; ++c) {
    for (int r = c; r < n; ++r)
      if (L(r, c) != 0) f.i.push_back(r), f.x.push_back(L(r, c));
    f.p.push_back(static_cast<int>(f.i.size()));
  }
  return f;
}

Rows right_hand_sides(int n) {
  Rows b(n, 3);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < 3; ++c) b(r, c) = std::cos(0.37 * r + 1.3 * c);
  return b;
}

void solve_on(int threads, const solver::TriangularSolve& s, const double* b, double* x, int width) {
#if defined(_OPENMP)
  const int original = omp_get_max_threads();
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  s.solve(b, x, width);
#if defined(_OPENMP)
  omp_set_num_threads(original);
#endif
}

Rows solve_on(int threads, const solver::TriangularSolve& s, const Rows& b) {
  Rows x(b.rows(), 3);
  solve_on(threads, s, b.data(), x.data(), 3);
  return x;
}

// A 15 × 7 grid ordered by one nested dissection by hand: the 7 × 7 blocks left and right of the
// middle column, then that column. Within a block the numbering is row by row, which is not a
// band of width 1 in the 7 × 7 block but still gives each column its parent just after it (the
// next grid cell is a neighbour or fills in): the tree of each block is a chain, so both end
// below the separator's first column.
constexpr int kGridW = 15, kGridH = 7;
std::vector<int> dissected_grid_order() {
  std::vector<int> perm;
  for (int part : {0, 1, 2})
    for (int y = 0; y < kGridH; ++y)
      for (int x = 0; x < kGridW; ++x)
        if ((part == 0 && x < 7) || (part == 1 && x > 7) || (part == 2 && x == 7)) perm.push_back(kGridW * y + x);
  return perm;
}

TEST(TriangularSolve, SplitsBelowTheSeparatorAndSolvesAsADenseCholesky) {
  const int h = kGridH, n = kGridW * kGridH;
  const std::vector<int> perm = dissected_grid_order();
  const Eigen::MatrixXd A = grid_matrix(kGridW, kGridH);
  const Factor f = factor_of(A, perm);
  solver::TriangularSolve s(n, f.p.data(), f.i.data(), perm.data());
  s.set_values(f.x.data());
  EXPECT_EQ(s.separator(), n - h);
  EXPECT_EQ(s.second(), 49);
  const Rows b = right_hand_sides(n);
  const Eigen::MatrixXd expected = A.llt().solve(b);
  const Rows one = solve_on(1, s, b), two = solve_on(2, s, b);
  EXPECT_LT((one - expected).norm(), 1e-12 * expected.norm());
  EXPECT_EQ((one - two).cwiseAbs().maxCoeff(), 0.0) << "one thread and two must agree bit for bit";
}

// Four vectors side by side in each row (width 12), and two and three (widths 6, 9): every
// vector's solution is the bits of its own width-3 solve, on one thread and on two. A width the
// solve does not have is refused by name.
TEST(TriangularSolve, SeveralVectorsSideBySideGiveEachOnesOwnBits) {
  const int n = kGridW * kGridH;
  const std::vector<int> perm = dissected_grid_order();
  const Factor f = factor_of(grid_matrix(kGridW, kGridH), perm);
  solver::TriangularSolve s(n, f.p.data(), f.i.data(), perm.data());
  s.set_values(f.x.data());
  ASSERT_LT(s.separator(), n);  // the split path, as the preconditioner's large factors take
  std::vector<Rows> single;
  for (int v = 0; v < 4; ++v) {
    Rows b(n, 3);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < 3; ++c) b(r, c) = std::cos(0.37 * r + 1.3 * c + 0.7 * v) + v;
    single.push_back(b);
  }
  std::vector<Rows> solved;
  for (const Rows& b : single) solved.push_back(solve_on(1, s, b));
  for (int vectors : {2, 3, 4})
    for (int threads : {1, 2}) {
      const int width = 3 * vectors;
      std::vector<double> b(static_cast<std::size_t>(n) * width), x(b.size());
      for (int r = 0; r < n; ++r)
        for (int v = 0; v < vectors; ++v)
          for (int c = 0; c < 3; ++c) b[width * r + 3 * v + c] = single[v](r, c);
      solve_on(threads, s, b.data(), x.data(), width);
      for (int r = 0; r < n; ++r)
        for (int v = 0; v < vectors; ++v)
          for (int c = 0; c < 3; ++c)
            ASSERT_EQ(x[width * r + 3 * v + c], solved[v](r, c)) << width << " wide, " << threads << " threads";
    }
  std::vector<double> b(4 * static_cast<std::size_t>(n)), x(b.size());
  try {
    s.solve(b.data(), x.data(), 4);
    ADD_FAILURE() << "width 4 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width 4"), std::string::npos) << e.what();
  }
}

// Values read in place through a map (the pattern's value k at x[at[k]], as from CHOLMOD's
// padded supernodes) give the solves of the same values in the pattern's order, bit for bit.
TEST(TriangularSolve, ValuesReadThroughAMapGiveTheSameSolves) {
  const int n = kGridW * kGridH;
  const std::vector<int> perm = dissected_grid_order();
  const Factor f = factor_of(grid_matrix(kGridW, kGridH), perm);
  const std::size_t nnz = f.x.size();
  // Elsewhere: in reverse order, each value behind a padding entry that must not be read.
  std::vector<double> elsewhere(2 * nnz + 1, std::nan(""));
  std::vector<std::uint32_t> at(nnz);
  for (std::size_t k = 0; k < nnz; ++k) at[k] = static_cast<std::uint32_t>(2 * (nnz - k)), elsewhere[at[k]] = f.x[k];
  solver::TriangularSolve direct(n, f.p.data(), f.i.data(), perm.data()),
      mapped(n, f.p.data(), f.i.data(), perm.data());
  direct.set_values(f.x.data());
  mapped.set_values(elsewhere.data(), at.data());
  const Rows b = right_hand_sides(n);
  const Rows x = solve_on(2, direct, b), y = solve_on(2, mapped, b);
  EXPECT_TRUE(x.allFinite());
  EXPECT_EQ((x - y).cwiseAbs().maxCoeff(), 0.0);
}

// A matrix whose factor in this order offers no split: solved serially, and right.
void expect_unsplit_and_right(const Eigen::MatrixXd& A, const std::vector<int>& perm) {
  const int n = static_cast<int>(A.rows());
  const Factor f = factor_of(A, perm);
  solver::TriangularSolve s(n, f.p.data(), f.i.data(), perm.data());
  s.set_values(f.x.data());
  EXPECT_EQ(s.separator(), n);
  const Rows b = right_hand_sides(n);
  const Eigen::MatrixXd expected = A.llt().solve(b);
  EXPECT_LT((solve_on(2, s, b) - expected).norm(), 1e-12 * expected.norm());
}

// A dense matrix: its factor is one supernode of 45 columns, which the solve takes in pieces of at
// most 16 (the wide kernels, the rows below four at a time and the rest one by one). Right, and
// each of four vectors side by side gets the bits of its own solve.
TEST(TriangularSolve, ADenseFactorIsSolvedInWideSupernodes) {
  const int n = 45;
  Eigen::MatrixXd A(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) A(r, c) = 1.0 / (1.0 + std::abs(r - c)) + (r == c ? n : 0.0);
  std::vector<int> perm(n);
  for (int k = 0; k < n; ++k) perm[k] = (7 * k) % n;  // 7 and 45 coprime: a permutation
  const Factor f = factor_of(A, perm);
  ASSERT_EQ(f.i.size(), static_cast<std::size_t>(n * (n + 1) / 2));  // dense: nothing dropped
  solver::TriangularSolve s(n, f.p.data(), f.i.data(), perm.data());
  s.set_values(f.x.data());
  EXPECT_EQ(s.separator(), n);  // a chain of columns: no split
  const Rows b = right_hand_sides(n);
  const Eigen::MatrixXd expected = A.llt().solve(b);
  const Rows one = solve_on(1, s, b);
  EXPECT_LT((one - expected).norm(), 1e-13 * expected.norm());
  std::vector<double> wide(12 * static_cast<std::size_t>(n)), x(wide.size());
  for (int r = 0; r < n; ++r)
    for (int v = 0; v < 4; ++v)
      for (int c = 0; c < 3; ++c) wide[12 * r + 3 * v + c] = b(r, c);
  solve_on(2, s, wide.data(), x.data(), 12);
  for (int r = 0; r < n; ++r)
    for (int v = 0; v < 4; ++v)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(x[12 * r + 3 * v + c], one(r, c)) << r << " " << v << " " << c;
}

// A chain (a path graph in its own order): every column has one child, nothing to split.
TEST(TriangularSolve, AChainIsSolvedSerially) {
  const int n = 50;
  std::vector<int> perm(n);
  for (int k = 0; k < n; ++k) perm[k] = n - 1 - k;
  expect_unsplit_and_right(grid_matrix(n, 1), perm);
}

// A tree whose halves do not come in two contiguous ranges (columns of both halves interleaved):
// the split is refused, and the solve is still right.
TEST(TriangularSolve, RefusesASplitThatIsNotContiguous) {
  const int w = 15, h = 7;
  std::vector<int> perm;
  for (int y = 0; y < h; ++y)  // left and right cells alternate, then the middle column
    for (int x = 0; x < 7; ++x) perm.push_back(w * y + x), perm.push_back(w * y + 8 + x);
  for (int y = 0; y < h; ++y) perm.push_back(w * y + 7);
  expect_unsplit_and_right(grid_matrix(w, h), perm);
}

}  // namespace

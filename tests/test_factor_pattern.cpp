// The symbolic factorisation (solver/factor_pattern.h) against the nonzeros of dense Cholesky
// factors: of random sparse SPD matrices, whose random values leave no entry of L zero by
// cancellation, under random permutations, and of a hand-made case.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "solver/factor_pattern.h"

namespace {

using namespace rbc;

struct Lower {  // a lower triangle in compressed columns
  std::vector<int> p{0}, i;
};

Lower lower_pattern(const Eigen::MatrixXd& A) {
  Lower l;
  for (int c = 0; c < A.cols(); ++c) {
    for (int r = c; r < A.rows(); ++r)
      if (A(r, c) != 0) l.i.push_back(r);
    l.p.push_back(static_cast<int>(l.i.size()));
  }
  return l;
}

// The dense factor's nonzeros, by columns, rows sorted.
std::vector<std::vector<int>> dense_factor_rows(const Eigen::MatrixXd& A, const std::vector<int>& perm) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd B(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) B(r, c) = A(perm[r], perm[c]);
  const Eigen::MatrixXd L = Eigen::LLT<Eigen::MatrixXd>(B).matrixL();
  std::vector<std::vector<int>> rows(n);
  for (int c = 0; c < n; ++c)
    for (int r = c; r < n; ++r)
      if (std::abs(L(r, c)) > 1e-13) rows[c].push_back(r);
  return rows;
}

void expect_pattern(const Eigen::MatrixXd& A, const std::vector<int>& perm) {
  const Lower a = lower_pattern(A);
  const int n = static_cast<int>(A.rows());
  const solver::FactorPattern f = solver::factor_pattern(n, a.p.data(), a.i.data(), perm.data());
  const std::vector<std::vector<int>> want = dense_factor_rows(A, perm);
  ASSERT_EQ(static_cast<int>(f.p.size()), n + 1);
  for (int c = 0; c < n; ++c) {
    const std::vector<int> got(f.i.begin() + f.p[c], f.i.begin() + f.p[c + 1]);
    EXPECT_EQ(got, want[c]) << "column " << c;
    // The elimination tree: a column's parent is its first row below the diagonal.
    EXPECT_EQ(f.parent[c], want[c].size() > 1 ? want[c][1] : -1) << "column " << c;
  }
}

TEST(FactorPattern, IsTheDenseCholeskysNonzerosForRandomMatricesAndOrders) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(0.1, 1.0);
  int fills = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 5 + trial * 3;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    std::uniform_int_distribution<int> vertex(0, n - 1);
    for (int e = 0; e < 2 * n; ++e) {
      const int a = vertex(rng), b = vertex(rng);
      if (a == b) continue;
      const double v = value(rng);
      A(a, b) = A(b, a) = -v;
    }
    for (int r = 0; r < n; ++r) A(r, r) = A.row(r).cwiseAbs().sum() + value(rng);  // dominant: SPD
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    expect_pattern(A, perm);
    const Lower a = lower_pattern(A);
    fills += solver::factor_pattern(n, a.p.data(), a.i.data(), perm.data()).p[n] > static_cast<int>(a.i.size());
  }
  EXPECT_GT(fills, 10);  // the cases fill in, so more than A's own pattern is being found
}

// By hand: an arrow whose tip is eliminated first fills everything; eliminated last, nothing.
TEST(FactorPattern, AnArrowFillsOnlyWhenItsHubGoesFirst) {
  const int n = 5;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) * 10;
  for (int k = 1; k < n; ++k) A(0, k) = A(k, 0) = 1;
  const Lower a = lower_pattern(A);
  std::vector<int> hub_first = {0, 1, 2, 3, 4}, hub_last = {1, 2, 3, 4, 0};
  EXPECT_EQ(solver::factor_pattern(n, a.p.data(), a.i.data(), hub_first.data()).p[n], n * (n + 1) / 2);
  EXPECT_EQ(solver::factor_pattern(n, a.p.data(), a.i.data(), hub_last.data()).p[n], 2 * n - 1);
  expect_pattern(A, hub_first);
  expect_pattern(A, hub_last);
}

}  // namespace

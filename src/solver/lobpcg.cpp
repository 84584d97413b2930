#include "solver/lobpcg.h"

#include <algorithm>
#include <cmath>

namespace rbc::solver {
namespace {

void project_out(const Eigen::MatrixXd& C, Eigen::MatrixXd& M) {
  if (C.cols() == 0) return;
  // Twice: one classical Gram–Schmidt pass leaves rounding of order ε·‖M‖ along C.
  for (int pass = 0; pass < 2; ++pass) M -= C * (C.transpose() * M);
}

// Scales each column to unit length (zero columns stay zero).
void normalise_columns(Eigen::MatrixXd& M) {
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    const double n = M.col(j).norm();
    if (n > 0) M.col(j) /= n;
  }
}

// Z such that M Z has orthonormal columns spanning M's well-determined directions (those whose
// Gram eigenvalue exceeds 1e-10 of the largest): through M's Gram matrix, so that any map applied
// to M (here A) follows by the same Z.
Eigen::MatrixXd orthonormal_basis(const Eigen::MatrixXd& M) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M.transpose() * M);
  const double top = es.eigenvalues().size() ? es.eigenvalues().maxCoeff() : 0;
  std::vector<int> keep;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    if (top > 0 && es.eigenvalues()[i] > 1e-10 * top) keep.push_back(static_cast<int>(i));
  Eigen::MatrixXd Z(M.cols(), keep.size());
  for (std::size_t j = 0; j < keep.size(); ++j)
    Z.col(j) = es.eigenvectors().col(keep[j]) / std::sqrt(es.eigenvalues()[keep[j]]);
  return Z;
}

}  // namespace

Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& M) {
  Eigen::MatrixXd Q = M;
  normalise_columns(Q);
  Q = Q * orthonormal_basis(Q);
  // A second pass on the now well-conditioned columns removes the Gram matrix's rounding.
  return Q * orthonormal_basis(Q);
}

LobpcgResult lobpcg(const std::function<void(const Eigen::MatrixXd&, Eigen::MatrixXd&)>& A,
                    const std::function<void(const Eigen::MatrixXd&, Eigen::MatrixXd&)>& T, const Eigen::MatrixXd& C,
                    Eigen::MatrixXd X0, const LobpcgOptions& o) {
  const Eigen::Index n = X0.rows(), k = X0.cols(), wanted = o.wanted > 0 ? std::min<Eigen::Index>(o.wanted, k) : k;
  LobpcgResult r;
  project_out(C, X0);
  Eigen::MatrixXd X = orthonormal_columns(X0), AX;
  A(X, AX);
  // Rayleigh–Ritz on the start.
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (X.transpose() * AX + AX.transpose() * X));
    X = X * es.eigenvectors();
    AX = AX * es.eigenvectors();
    r.values = es.eigenvalues();
  }
  Eigen::MatrixXd P(n, 0), AP(n, 0), W, AW;
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    const Eigen::MatrixXd R = AX - X * r.values.asDiagonal();
    r.residuals = R.colwise().norm().transpose();
    r.converged = true;
    double worst = 0;  // for the progress line only: a NaN residual must not count as converged
    for (Eigen::Index i = 0; i < wanted; ++i) {
      const double bound = o.tolerance * std::max(std::abs(r.values[i]), o.floor);
      r.converged &= r.residuals[i] <= bound;
      worst = std::max(worst, r.residuals[i] / bound);
    }
    if (o.progress) o.progress(r.iterations, r.values[0], worst);
    if (r.converged) break;
    // S = [X W P] with orthonormal columns, so that Rayleigh–Ritz needs no Gram matrix: the new
    // direction W = T R made orthogonal to X, P and C and orthonormalised (dependent directions
    // dropped) before A is applied to it.
    T(R, W);
    for (int pass = 0; pass < 2; ++pass) {
      project_out(C, W);
      W -= X * (X.transpose() * W);
      if (P.cols() > 0) W -= P * (P.transpose() * W);
    }
    W = orthonormal_columns(W);
    A(W, AW);
    const Eigen::Index m = X.cols() + W.cols() + P.cols();
    Eigen::MatrixXd S(n, m), AS(n, m);
    S << X, W, P;
    AS << AX, AW, AP;
    const Eigen::MatrixXd M = S.transpose() * AS;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(0.5 * (M + M.transpose()));
    const Eigen::MatrixXd Y = ritz.eigenvectors().leftCols(k);  // coefficients in S
    r.values = ritz.eigenvalues().head(k);
    // The new direction: the part of the step that does not come from X, made orthogonal to the
    // new X and orthonormal, A following each linear map.
    Eigen::MatrixXd Pn = S.rightCols(m - k) * Y.bottomRows(m - k), APn = AS.rightCols(m - k) * Y.bottomRows(m - k);
    X = S * Y;
    AX = AS * Y;
    const Eigen::MatrixXd c = X.transpose() * Pn;
    Pn -= X * c;
    APn -= AX * c;
    const Eigen::MatrixXd Z = orthonormal_basis(Pn);
    P = Pn * Z;
    AP = APn * Z;
  }
  r.values.conservativeResize(wanted);
  r.vectors = X.leftCols(wanted);
  r.residuals = (AX.leftCols(wanted) - r.vectors * r.values.asDiagonal()).colwise().norm().transpose();
  return r;
}

}  // namespace rbc::solver

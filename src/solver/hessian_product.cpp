#include "solver/hessian_product.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace rbc::solver {

HessianProduct::HessianProduct(Problem& problem, std::vector<double> x, unsigned mask,
                               std::vector<energy::Property> held)
    : problem_(problem), x_(std::move(x)), mask_(mask) {
  const int n = static_cast<int>(x_.size());
  h_ = 1e-5 * problem_.mean_length(x_);
  std::vector<double> g;
  problem_.evaluate(x_, g, mask_);
  ++evaluations_;
  for (energy::Property p : held) {
    held_.push_back(&problem_.global_measure(p));
    held_gradients_.emplace_back(n);
    problem_.measure_gradient(*held_.back(), x_, held_gradients_.back());
  }
  // λ minimising ‖∇U − Σ λ_k ∇Q_k‖₂: the multipliers of the constrained equilibrium.
  const int m = static_cast<int>(held_.size());
  lambda_.assign(m, 0.0);
  if (m > 0) {
    Eigen::MatrixXd N(n, m);
    for (int k = 0; k < m; ++k) N.col(k) = Eigen::Map<const Eigen::VectorXd>(held_gradients_[k].data(), n);
    const Eigen::VectorXd l = N.colPivHouseholderQr().solve(Eigen::Map<const Eigen::VectorXd>(g.data(), n));
    for (int k = 0; k < m; ++k) lambda_[k] = l[k];
  }
}

void HessianProduct::lagrangian_gradient(std::span<const double> y, std::vector<double>& out) {
  problem_.evaluate(y, out, mask_);
  ++evaluations_;
  work_.resize(out.size());
  for (std::size_t k = 0; k < held_.size(); ++k) {
    problem_.measure_gradient(*held_[k], y, work_);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] -= lambda_[k] * work_[i];
  }
}

void HessianProduct::apply(std::span<const double> v, std::span<double> out) {
  double scale = 0;
  for (double c : v) scale = std::max(scale, std::abs(c));
  if (scale == 0) {
    std::fill(out.begin(), out.end(), 0.0);
    return;
  }
  const double step = h_ / scale;  // a displacement of h at the vertex that moves most
  y_.resize(x_.size());
  for (std::size_t i = 0; i < x_.size(); ++i) y_[i] = x_[i] + step * v[i];
  lagrangian_gradient(y_, plus_);
  for (std::size_t i = 0; i < x_.size(); ++i) y_[i] = x_[i] - step * v[i];
  lagrangian_gradient(y_, minus_);
  for (std::size_t i = 0; i < x_.size(); ++i) out[i] = (plus_[i] - minus_[i]) / (2 * step);
}

std::vector<double> dense_hessian(HessianProduct& H) {
  const std::size_t n = H.x().size();
  std::vector<double> M(n * n), e(n, 0.0), column(n);
  for (std::size_t j = 0; j < n; ++j) {
    e[j] = 1;
    H.apply(e, column);
    e[j] = 0;
    std::copy(column.begin(), column.end(), M.begin() + j * n);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j) M[i * n + j] = M[j * n + i] = 0.5 * (M[i * n + j] + M[j * n + i]);
  return M;
}

}  // namespace rbc::solver

#include "solver/hessian_product.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "geometry/geometry.h"

namespace rbc::solver {

namespace {

// Adds c ∇θ_j (the hinge's four vertices) to g.
void add_angle_gradient(const geometry::Geometry& geo, const mesh::TriMesh& mesh, int j, double c,
                        std::span<double> g) {
  double grad[12];
  geo.angle_gradient(j, grad);
  const mesh::Edge& e = mesh.edges()[j];
  const int vertices[4] = {e.v1, e.v2, e.w3, e.w4};
  for (int k = 0; k < 4; ++k)
    for (int a = 0; a < 3; ++a) g[3 * vertices[k] + a] += c * grad[3 * k + a];
}

}  // namespace

HessianProduct::HessianProduct(Problem& problem, std::vector<double> x, unsigned mask,
                               std::vector<energy::Property> held, std::vector<int> hinges)
    : problem_(problem), x_(std::move(x)), mask_(mask), hinges_(std::move(hinges)) {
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
  // (λ, μ) minimising ‖∇U − Σ λ_k ∇Q_k − Σ μ_j ∇θ_j‖₂: the multipliers of the constrained
  // equilibrium.
  const int m = static_cast<int>(held_.size()), k_hinges = static_cast<int>(hinges_.size());
  lambda_.assign(m, 0.0);
  mu_.assign(k_hinges, 0.0);
  if (k_hinges > 0) {
    const geometry::Geometry& geo = problem_.geometry_at(x_, geometry::kAngles);
    for (int j = 0; j < k_hinges; ++j)
      add_angle_gradient(geo, problem_.mesh(), hinges_[j], 1.0, held_gradients_.emplace_back(n, 0.0));
  }
  if (m + k_hinges > 0) {
    Eigen::MatrixXd N(n, m + k_hinges);
    for (int k = 0; k < m + k_hinges; ++k) N.col(k) = Eigen::Map<const Eigen::VectorXd>(held_gradients_[k].data(), n);
    const Eigen::VectorXd l = N.completeOrthogonalDecomposition().solve(Eigen::Map<const Eigen::VectorXd>(g.data(), n));
    for (int k = 0; k < m; ++k) lambda_[k] = l[k];
    for (int j = 0; j < k_hinges; ++j) mu_[j] = l[m + j];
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
  if (hinges_.empty()) return;
  const geometry::Geometry& geo = problem_.geometry_at(y, geometry::kAngles);
  for (std::size_t j = 0; j < hinges_.size(); ++j) add_angle_gradient(geo, problem_.mesh(), hinges_[j], -mu_[j], out);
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

#include "solver/split_hinges.h"

#include <algorithm>
#include <cmath>

namespace rbc::solver {

SplitHinges::SplitHinges(const energy::GlobalTerm* diad, const geometry::Geometry& g, double D0)
    : diad_(diad), D0_(D0) {
  if (diad && diad->law_of_measure(diad->measure().value(g)).du > 0) size_ = g.mesh().num_edges();
}

void SplitHinges::start(const geometry::Geometry& g, double* p, double* n) const {
  for (int j = 0; j < size_; ++j) p[j] = std::max(g.angle(j), 0.0), n[j] = std::max(-g.angle(j), 0.0);
}

double SplitHinges::measure_change(const geometry::Geometry& g, const double* p, const double* n) const {
  double s = 0;
  for (int j = 0; j < size_; ++j) s += g.length(j) * (p[j] + n[j] - std::abs(g.angle(j)));
  return D0_ * s;
}

void SplitHinges::measure_change_gradient(const geometry::Geometry& g, const double* p, const double* n,
                                          std::span<double> gx, double* dp, double* dn) const {
  geometry::Adjoint adj;
  adj.reset(g.mesh());
  for (int j = 0; j < size_; ++j) {
    const double t = g.angle(j);
    adj.dl[j] = D0_ * (p[j] + n[j] - std::abs(t));
    adj.dtheta[j] = -D0_ * g.length(j) * geometry::smooth_sign(t, 0);
    dp[j] = dn[j] = D0_ * g.length(j);
  }
  g.backprop(adj, gx);
}

void SplitHinges::row_pattern(const mesh::TriMesh& m, int first_row, int p_column, int n_column, int* rows,
                              int* cols) const {
  for (int j = 0; j < size_; ++j) {
    const mesh::Edge& e = m.edges()[j];
    for (int v : {e.v1, e.v2, e.w3, e.w4})
      for (int i = 0; i < 3; ++i) *rows++ = first_row + j, *cols++ = 3 * v + i;
    *rows++ = first_row + j, *cols++ = p_column + j;
    *rows++ = first_row + j, *cols++ = n_column + j;
  }
}

void SplitHinges::row_values(const geometry::Geometry& g, double* values) const {
  for (int j = 0; j < size_; ++j, values += kRowEntries) {
    g.angle_gradient(j, values);
    values[12] = -1, values[13] = 1;
  }
}

void SplitHinges::row_residuals(const geometry::Geometry& g, const double* p, const double* n, double* out) const {
  for (int j = 0; j < size_; ++j) out[j] = g.angle(j) - p[j] + n[j];
}

std::vector<int> SplitHinges::to_exact_residual(const geometry::Geometry& g, std::span<const double> mu, double du,
                                                std::span<double> grad) const {
  std::vector<int> corner;
  geometry::Adjoint adj;
  adj.reset(g.mesh());
  for (int j = 0; j < size_; ++j) {
    adj.dtheta[j] = -mu[j];
    const double t = g.angle(j);
    if (std::abs(t) >= geometry::kCornerAngle) continue;
    corner.push_back(j);
    const double b = std::max(du, 0.0) * D0_ * g.length(j);
    adj.dtheta[j] += std::clamp(mu[j], -b, b) - du * D0_ * g.length(j) * geometry::smooth_sign(t, 0);
  }
  g.backprop(adj, grad);
  return corner;
}

}  // namespace rbc::solver

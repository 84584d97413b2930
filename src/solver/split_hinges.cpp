#include "solver/split_hinges.h"

#include <algorithm>
#include <cmath>

namespace rbc::solver {
namespace {

std::array<int, 4> hinge_vertices(const mesh::Edge& e) {
  return {e.v1, e.v2, e.w3, e.w4};
}

// grad[v] += c · ∂θ_j/∂x_v over the hinge's four vertices.
void add_angle_gradient(const geometry::Geometry& g, int j, double c, std::span<double> grad) {
  const auto v = hinge_vertices(g.mesh().edges()[j]);
  double dt[12];
  g.angle_gradient(j, dt);
  for (int n = 0; n < 4; ++n)
    for (int i = 0; i < 3; ++i) grad[3 * v[n] + i] += c * dt[3 * n + i];
}

// grad[v] += c · ∂l_j/∂x_v over the edge's two ends.
void add_length_gradient(const geometry::Geometry& g, int j, double c, std::span<double> grad) {
  const mesh::Edge& e = g.mesh().edges()[j];
  double dl[6];
  g.length_gradient(j, dl);
  for (int i = 0; i < 3; ++i) grad[3 * e.v1 + i] += c * dl[i], grad[3 * e.v2 + i] += c * dl[3 + i];
}

}  // namespace

SplitHinges::SplitHinges(const energy::GlobalTerm* diad, const geometry::Geometry& g, double D0)
    : diad_(diad), D0_(D0) {
  if (!diad || diad->law_of_measure(diad->measure().value(g)).du <= 0) return;
  edges_.resize(g.mesh().num_edges());
  for (int j = 0; j < g.mesh().num_edges(); ++j) edges_[j] = j;
}

void SplitHinges::start(const geometry::Geometry& g, double* p, double* n) const {
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const double t = g.angle(edges_[k]);
    p[k] = std::max(t, 0.0), n[k] = std::max(-t, 0.0);
  }
}

double SplitHinges::measure_change(const geometry::Geometry& g, const double* p, const double* n) const {
  double s = 0;
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const int j = edges_[k];
    s += g.length(j) * (p[k] + n[k] - std::abs(g.angle(j)));
  }
  return D0_ * s;
}

void SplitHinges::measure_change_gradient(const geometry::Geometry& g, const double* p, const double* n,
                                          std::span<double> gx, double* dp, double* dn) const {
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const int j = edges_[k];
    const double t = g.angle(j);
    add_length_gradient(g, j, D0_ * (p[k] + n[k] - std::abs(t)), gx);
    add_angle_gradient(g, j, -D0_ * g.length(j) * geometry::smooth_sign(t, 0), gx);
    dp[k] = dn[k] = D0_ * g.length(j);
  }
}

void SplitHinges::row_pattern(const mesh::TriMesh& m, int first_row, int p_column, int n_column, int* rows,
                              int* cols) const {
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const int row = first_row + static_cast<int>(k);
    const auto v = hinge_vertices(m.edges()[edges_[k]]);
    for (int q = 0; q < 4; ++q)
      for (int i = 0; i < 3; ++i) *rows++ = row, *cols++ = 3 * v[q] + i;
    *rows++ = row, *cols++ = p_column + static_cast<int>(k);
    *rows++ = row, *cols++ = n_column + static_cast<int>(k);
  }
}

void SplitHinges::row_values(const geometry::Geometry& g, double* values) const {
  for (std::size_t k = 0; k < edges_.size(); ++k, values += kRowEntries) {
    g.angle_gradient(edges_[k], values);
    values[12] = -1, values[13] = 1;
  }
}

void SplitHinges::row_residuals(const geometry::Geometry& g, const double* p, const double* n, double* out) const {
  for (std::size_t k = 0; k < edges_.size(); ++k) out[k] = g.angle(edges_[k]) - p[k] + n[k];
}

int SplitHinges::add_corner_subgradient(const geometry::Geometry& g, std::span<const double> mu, double du,
                                        std::span<double> grad) const {
  int corner = 0;
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const int j = edges_[k];
    const double t = g.angle(j);
    if (std::abs(t) >= geometry::kCornerAngle) continue;
    ++corner;
    const double b = std::max(du, 0.0) * D0_ * g.length(j);
    add_angle_gradient(g, j, std::clamp(mu[k], -b, b) - du * D0_ * g.length(j) * geometry::smooth_sign(t, 0), grad);
  }
  return corner;
}

}  // namespace rbc::solver

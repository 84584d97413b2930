#pragma once
// Measures: the dimensionless variation δ of one geometric property, per element or global,
// and how ∂U/∂δ flows back onto the primitive quantities (l, θ, a, V) of geometry/geometry.h.
//
// Element measures: count(), delta(g, e), scatter(g, e, dU/dδ, adj).
// Global measures:  value(g) = Q, and scatter(g, dU/dQ, adj); the term forms δ = (Q − Q0)/N.
// The global ones are also what the constrained formulation uses as constraints.
#include <cmath>
#include <vector>

#include "geometry/geometry.h"

namespace rbc::energy {

using geometry::Adjoint;
using geometry::Geometry;

/// δ_j = l_j / l0_j − 1 (springs).
struct SpringStretch {
  std::vector<double> l0;
  static constexpr unsigned needs = geometry::kLengths;
  int count() const { return static_cast<int>(l0.size()); }
  double delta(const Geometry& g, int j) const { return g.length(j) / l0[j] - 1; }
  void scatter(const Geometry&, int j, double c, Adjoint& adj) const { adj.dl[j] += c / l0[j]; }
};

/// δ_t = a_t / a0_t − 1 (local area).
struct TriangleStretch {
  std::vector<double> a0;
  static constexpr unsigned needs = geometry::kAreas;
  int count() const { return static_cast<int>(a0.size()); }
  double delta(const Geometry& g, int t) const { return g.area(t) / a0[t] - 1; }
  void scatter(const Geometry&, int t, double c, Adjoint& adj) const { adj.da[t] += c / a0[t]; }
};

/// Nonlinear bending: δm_j = (m_j − m0)/m_c with m_j = θ_j l_j / a_j^s (MODEL §4.2).
struct EdgeCurvature {
  int edges;
  double m0, mc;
  static constexpr unsigned needs = geometry::kAngles;
  int count() const { return edges; }
  double delta(const Geometry& g, int j) const { return (g.angle(j) * g.length(j) / g.edge_area(j) - m0) / mc; }
  void scatter(const Geometry& g, int j, double c, Adjoint& adj) const {
    const double s = g.edge_area(j), l = g.length(j), t = g.angle(j), k = c / mc;
    adj.dtheta[j] += k * l / s;
    adj.dl[j] += k * t / s;
    const double ds = -k * t * l / (s * s) / 3.0;  // a^s = (a_A + a_B)/3
    const mesh::Edge& e = g.mesh().edges()[j];
    adj.da[e.fa] += ds;
    adj.da[e.fb] += ds;
  }
};

/// Classic bending: ψ_j = (m_j − m0) √a_j^s, so (kb/2) ψ² = (kb/2)(m_j − m0)² a_j^s (MODEL §4.2).
struct BendingDensity {
  int edges;
  double m0;
  static constexpr unsigned needs = geometry::kAngles;
  int count() const { return edges; }
  double delta(const Geometry& g, int j) const {
    const double s = g.edge_area(j);
    return g.angle(j) * g.length(j) / std::sqrt(s) - m0 * std::sqrt(s);
  }
  void scatter(const Geometry& g, int j, double c, Adjoint& adj) const {
    const double s = g.edge_area(j), rs = std::sqrt(s), l = g.length(j), t = g.angle(j);
    adj.dtheta[j] += c * l / rs;
    adj.dl[j] += c * t / rs;
    const double ds = c * (-0.5 * t * l / (s * rs) - 0.5 * m0 / rs) / 3.0;
    const mesh::Edge& e = g.mesh().edges()[j];
    adj.da[e.fa] += ds;
    adj.da[e.fb] += ds;
  }
};

/// A = Σ a_t.
struct TotalAreaMeasure {
  static constexpr unsigned needs = geometry::kAreas;
  double value(const Geometry& g) const { return g.total_area(); }
  void scatter(const Geometry&, double c, Adjoint& adj) const {
    for (double& d : adj.da) d += c;
  }
};

/// V = (1/6) Σ x_p·(x_q × x_r).
struct VolumeMeasure {
  static constexpr unsigned needs = geometry::kVolume;
  double value(const Geometry& g) const { return g.volume(); }
  void scatter(const Geometry&, double c, Adjoint& adj) const { adj.dV += c; }
};

/// ΔA = D0 Σ l θ (direction-dependent area difference).
struct DdadMeasure {
  double D0;
  static constexpr unsigned needs = geometry::kAngles;
  double value(const Geometry& g) const { return g.delta_a(D0); }
  void scatter(const Geometry& g, double c, Adjoint& adj) const {
    for (int j = 0; j < g.mesh().num_edges(); ++j) {
      adj.dl[j] += c * D0 * g.angle(j);
      adj.dtheta[j] += c * D0 * g.length(j);
    }
  }
};

/// ΔA′ = D0 Σ l |θ|_ϵ (direction-independent area difference; ϵ = 0 is the exact |θ|).
struct DiadMeasure {
  double D0, eps;
  static constexpr unsigned needs = geometry::kAngles;
  double value(const Geometry& g) const { return g.delta_a_prime(D0, eps); }
  void scatter(const Geometry& g, double c, Adjoint& adj) const {
    for (int j = 0; j < g.mesh().num_edges(); ++j) {
      adj.dl[j] += c * D0 * geometry::smooth_abs(g.angle(j), eps);
      adj.dtheta[j] += c * D0 * g.length(j) * geometry::smooth_sign(g.angle(j), eps);
    }
  }
};

}  // namespace rbc::energy

#pragma once
// Measures: the dimensionless variation δ of one geometric property, per element or global,
// and how ∂U/∂δ flows back onto the primitive quantities (l, θ, a, V) of geometry/geometry.h.
//
// Element measures: count(), delta(g, e), chain(g, e, c, sink).
// Global measures:  value(g) = Q, and chain(g, c, sink); the term forms δ = (Q − Q0)/N.
// chain() states ∂δ/∂(l, θ, a, V) once; the sink decides what to do with it: accumulate an
// adjoint for the gradient (AdjointSink), or build one element's local gradient for its
// Gauss–Newton block (LocalGradientSink). The global measures also serve as the constraints of
// the constrained formulation.
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "geometry/geometry.h"

namespace rbc::energy {

using geometry::Adjoint;
using geometry::Geometry;

/// Accumulates c·∂δ/∂(primitive) into an adjoint.
struct AdjointSink {
  Adjoint& adj;
  void length(int j, double c) { adj.dl[j] += c; }
  void angle(int j, double c) { adj.dtheta[j] += c; }
  void area(int t, double c) { adj.da[t] += c; }
  void edge_area(int j, double c) { adj.ds[j] += c; }  // c·(∇a_A + ∇a_B) of edge j's faces
  void volume(double c) { adj.dV += c; }
  void coordinate(int v, const double* e, double c) {
    for (int k = 0; k < 3; ++k) adj.dx[3 * v + k] += c * e[k];
  }
};

/// The gradient of one element's δ with respect to its vertices: four for a hinge, a vertex and its
/// 1-ring for the vertex bending (vertex_bending.h).
struct LocalGradient {
  static constexpr int kCapacity = 32;
  int count = 0;
  int vertex[kCapacity];
  double value[3 * kCapacity];
  void add(int v, const double* g3, double c) {
    int k = 0;
    while (k < count && vertex[k] != v) ++k;
    if (k == count) {
      if (count == kCapacity) throw std::length_error("a vertex with more than 31 neighbours");
      vertex[count++] = v;
      value[3 * k] = value[3 * k + 1] = value[3 * k + 2] = 0;
    }
    for (int i = 0; i < 3; ++i) value[3 * k + i] += c * g3[i];
  }
};

/// Builds a LocalGradient from the measure's chain rule and the geometry's element kernels.
struct LocalGradientSink {
  const Geometry& g;
  LocalGradient& out;
  void length(int j, double c) {
    double k[6];
    g.length_gradient(j, k);
    const mesh::Edge& e = g.mesh().edges()[j];
    out.add(e.v1, k, c), out.add(e.v2, k + 3, c);
  }
  void angle(int j, double c) {
    double k[12];
    g.angle_gradient(j, k);
    const mesh::Edge& e = g.mesh().edges()[j];
    out.add(e.v1, k, c), out.add(e.v2, k + 3, c), out.add(e.w3, k + 6, c), out.add(e.w4, k + 9, c);
  }
  void area(int t, double c) {
    double k[9];
    g.area_gradient(t, k);
    const mesh::Face& f = g.mesh().faces()[t];
    out.add(f[0], k, c), out.add(f[1], k + 3, c), out.add(f[2], k + 6, c);
  }
  void edge_area(int j, double c) {
    area(g.mesh().edges()[j].fa, c);
    area(g.mesh().edges()[j].fb, c);
  }
  void coordinate(int v, const double* e, double c) { out.add(v, e, c); }
};

/// The reciprocals of reference values: the term loops multiply by them, since a division costs
/// the core as much as a dozen multiplications.
inline std::vector<double> reciprocals(const std::vector<double>& v) {
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) r[i] = 1 / v[i];
  return r;
}

/// δ_j = l_j / l0_j − 1 (springs).
struct SpringStretch {
  explicit SpringStretch(std::vector<double> lengths) : l0(std::move(lengths)), inv_l0(reciprocals(l0)) {}
  std::vector<double> l0, inv_l0;
  static constexpr unsigned needs = geometry::kLengths;
  int count() const { return static_cast<int>(l0.size()); }
  static constexpr bool on_faces = false;
  // (l − l0)/l0 rather than l/l0 − 1: exactly 0 at rest, and no cancellation near it.
  double delta(const Geometry& g, int j) const { return (g.length(j) - l0[j]) * inv_l0[j]; }
  template <class Sink>
  void chain(const Geometry&, int j, double c, Sink& s) const {
    s.length(j, c * inv_l0[j]);
  }
  /// c ∇²δ_j = (c/l0_j) ∇²l_j: the blocks (I − êêᵀ)/l on the diagonal, −(I − êêᵀ)/l between the
  /// ends. With c = U′ > 0 (tension) it is positive semi-definite: the transverse stiffness a
  /// stretched spring has and its Gauss–Newton part lacks.
  template <class BlockSink>
  void add_curvature(const Geometry& g, int j, double c, BlockSink& out) const {
    const mesh::Edge& E = g.mesh().edges()[j];
    const double k = c * inv_l0[j] / g.length(j);
    double grad[6], diag[9], off[9];
    g.length_gradient(j, grad);
    const double* e = grad + 3;  // ∂l/∂x_v2 = ê
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) diag[3 * r + q] = k * ((r == q) - e[r] * e[q]), off[3 * r + q] = -diag[3 * r + q];
    const int hi = std::max(E.v1, E.v2), lo = std::min(E.v1, E.v2);
    out.add(E.v1, E.v1, diag);
    out.add(E.v2, E.v2, diag);
    out.add(hi, lo, off);  // symmetric: the (hi, lo) block equals its transpose
  }
};

/// δ_t = a_t / a0_t − 1 (local area).
struct TriangleStretch {
  explicit TriangleStretch(std::vector<double> areas) : a0(std::move(areas)), inv_a0(reciprocals(a0)) {}
  std::vector<double> a0, inv_a0;
  static constexpr unsigned needs = geometry::kAreas;
  int count() const { return static_cast<int>(a0.size()); }
  static constexpr bool on_faces = true;
  double delta(const Geometry& g, int t) const { return (g.area(t) - a0[t]) * inv_a0[t]; }
  template <class Sink>
  void chain(const Geometry&, int t, double c, Sink& s) const {
    s.area(t, c * inv_a0[t]);
  }
};

/// Nonlinear bending: δm_j = (m_j − m0)/m_c with m_j = θ_j l_j / a_j^s (docs/model.md §4.2).
struct EdgeCurvature {
  EdgeCurvature(int count, double target, double scale) : edges(count), m0(target), inv_mc(1 / scale) {}
  int edges;
  double m0, inv_mc;  // 1/m_c
  static constexpr unsigned needs = geometry::kAngles;
  int count() const { return edges; }
  static constexpr bool on_faces = false;
  double delta(const Geometry& g, int j) const {
    return (g.angle(j) * g.length(j) * g.inverse_edge_area(j) - m0) * inv_mc;
  }
  template <class Sink>
  void chain(const Geometry& g, int j, double c, Sink& sink) const {
    const double r = g.inverse_edge_area(j), l = g.length(j), t = g.angle(j), k = c * inv_mc;
    sink.angle(j, k * l * r);
    sink.length(j, k * t * r);
    sink.edge_area(j, -k * t * l * r * r * (1.0 / 3));  // a^s = (a_A + a_B)/3
  }
};

/// Classic bending: ψ_j = (m_j − m0) √a_j^s, so (kb/2) ψ² = (kb/2)(m_j − m0)² a_j^s (docs/model.md §4.2).
struct BendingDensity {
  int edges;
  double m0;
  static constexpr unsigned needs = geometry::kAngles;
  int count() const { return edges; }
  static constexpr bool on_faces = false;
  double delta(const Geometry& g, int j) const {
    const double rs = std::sqrt(g.edge_area(j));
    return g.angle(j) * g.length(j) / rs - m0 * rs;
  }
  template <class Sink>
  void chain(const Geometry& g, int j, double c, Sink& sink) const {
    const double r = 1 / std::sqrt(g.edge_area(j)), l = g.length(j), t = g.angle(j);  // 1/√a^s
    sink.angle(j, c * l * r);
    sink.length(j, c * t * r);
    sink.edge_area(j, c * (-0.5 * t * l * r * r * r - 0.5 * m0 * r) * (1.0 / 3));
  }
};

/// A = Σ a_t.
struct TotalAreaMeasure {
  static constexpr unsigned needs = geometry::kAreas;
  double value(const Geometry& g) const { return g.total_area(); }
  template <class Sink>
  void chain(const Geometry& g, double c, Sink& s) const {
    for (int t = 0; t < g.mesh().num_faces(); ++t) s.area(t, c);
  }
};

/// V = (1/6) Σ x_p·(x_q × x_r).
struct VolumeMeasure {
  static constexpr unsigned needs = geometry::kVolume;
  double value(const Geometry& g) const { return g.volume(); }
  template <class Sink>
  void chain(const Geometry&, double c, Sink& s) const {
    s.volume(c);
  }
};

/// ΔA = D0 Σ l θ (direction-dependent area difference).
struct DdadMeasure {
  double D0;
  static constexpr unsigned needs = geometry::kAngles;
  double value(const Geometry& g) const { return g.delta_a(D0); }
  template <class Sink>
  void chain(const Geometry& g, double c, Sink& s) const {
    for (int j = 0; j < g.mesh().num_edges(); ++j) {
      s.length(j, c * D0 * g.angle(j));
      s.angle(j, c * D0 * g.length(j));
    }
  }
};

/// ΔA′ = D0 Σ l |θ|_ϵ (direction-independent area difference; ϵ = 0 is the exact |θ|). `corner`
/// is the kink continuation's own smoothing (solver/kink_continuation.h), never a config key:
/// |θ| is replaced only where |θ| < w, and exact elsewhere, so that, unlike √(θ² + ϵ²) − ϵ, it
/// leaves every curved hinge's |θ|, and so ΔA′ and U′, as they are.
struct DiadMeasure {
  double D0, eps, corner = 0;
  static constexpr unsigned needs = geometry::kAngles;
  // Inside the corner, w (3/8 + 3/4 u² − 1/8 u⁴) with u = θ/w: equal to |θ| with its first two
  // derivatives at |θ| = w (C², which L-BFGS needs: a Huber-like C¹ kink in the curvature stalled).
  double abs(double t) const {
    if (corner <= 0) return geometry::smooth_abs(t, eps);
    const double u = t / corner;
    return std::abs(u) < 1 ? corner * (0.375 + u * u * (0.75 - 0.125 * u * u)) : std::abs(t);
  }
  double sign(double t) const {
    if (corner <= 0) return geometry::smooth_sign(t, eps);
    const double u = t / corner;
    return std::abs(u) < 1 ? u * (1.5 - 0.5 * u * u) : (t > 0 ? 1.0 : -1.0);
  }
  /// d²|θ|/dθ² (0 for the exact |θ| away from its corner).
  double curvature(double t) const {
    if (corner > 0) return std::abs(t) < corner ? 1.5 * (1 - t * t / (corner * corner)) / corner : 0;
    return eps > 0 ? eps * eps / std::pow(t * t + eps * eps, 1.5) : 0;
  }
  double width() const { return corner > 0 ? corner : eps; }
  double value(const Geometry& g) const {
    if (corner <= 0) return g.delta_a_prime(D0, eps);
    double s = 0;
    for (int j = 0; j < g.mesh().num_edges(); ++j) s += g.length(j) * abs(g.angle(j));
    return D0 * s;
  }
  template <class Sink>
  void chain(const Geometry& g, double c, Sink& s) const {
    if (corner <= 0 && eps <= 0) {  // the exact |θ| (the default), decided once rather than per edge
      for (int j = 0; j < g.mesh().num_edges(); ++j) {
        const double t = g.angle(j);
        s.length(j, c * D0 * std::abs(t));
        s.angle(j, c * D0 * g.length(j) * geometry::smooth_sign(t, 0));
      }
      return;
    }
    for (int j = 0; j < g.mesh().num_edges(); ++j) {
      s.length(j, c * D0 * abs(g.angle(j)));
      s.angle(j, c * D0 * g.length(j) * sign(g.angle(j)));
    }
  }
};

/// S = (x̄₊ − x̄₋)·ê: how far apart along the unit axis ê the centroids of two vertex patches lie
/// (the contact regions of an external load, docs/model.md §12). Linear in x: ∂S/∂x_v = ±ê/|P±|.
struct PatchSeparation {
  std::vector<int> plus, minus;
  std::array<double, 3> axis;
  static constexpr unsigned needs = geometry::kCoordinates;
  double value(const Geometry& g) const { return centroid(g, plus) - centroid(g, minus); }
  template <class Sink>
  void chain(const Geometry&, double c, Sink& s) const {
    for (int v : plus) s.coordinate(v, axis.data(), c / plus.size());
    for (int v : minus) s.coordinate(v, axis.data(), -c / minus.size());
  }

 private:
  double centroid(const Geometry& g, const std::vector<int>& patch) const {
    double sum = 0;
    for (int v : patch)
      for (int k = 0; k < 3; ++k) sum += g.x()[3 * v + k] * axis[k];
    return sum / patch.size();
  }
};

}  // namespace rbc::energy

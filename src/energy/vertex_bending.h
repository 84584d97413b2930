#pragma once
// Helfrich bending on vertices (Jülicher's discretisation, as Mirheo and trimem use it):
// U = Σ_v (κ/2)(2H_v − c0)² A_v, with the integrated mean curvature M_v = ¼ Σ_{j∋v} l_j θ_j and
// the vertex area A_v = ⅓ Σ_{t∋v} a_t, so 2H_v = 2M_v/A_v. Unlike the per-edge form of [T]
// (measures.h: BendingDensity), whose Σ m_j² a_j^s sees the edge-to-edge scatter of m_j and so
// rewards moving vertices along the surface, this energy converges to (κ/2)∫(2H − c0)² dA under
// refinement (docs/model.md §4.2). Like every term it is a function of l, θ and a only.
#include <vector>

#include "energy/measures.h"
#include "energy/term.h"

namespace rbc::energy {

class VertexBending final : public Term {
 public:
  /// κ (ε) and the spontaneous curvature c0 = 2H0 (1/µm; the scene's model.m0).
  VertexBending(const mesh::TriMesh& mesh, double kappa, double c0);
  Property property() const override { return Property::Bending; }
  LawKind law() const override { return LawKind::Quadratic; }
  unsigned needs() const override { return geometry::kAngles; }
  double evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const override;
  LimitUsage limit_usage(const Geometry&) const override { return {}; }
  /// Σ_v κ ∇ψ_v ∇ψ_vᵀ with ψ_v = (2M_v − c0 A_v)/√A_v (U = Σ (κ/2) ψ_v²): couples each vertex's
  /// 1-ring, every pair of it.
  void gauss_newton(const Geometry& g, BlockSink& out) const override;
  /// With U_v(M, A) = (κ/2)(4M²/A − 4c0M + c0²A), ∇²U = Σ_v (4κ/A)(∇M − (M/A)∇A)(…)ᵀ + ∂U/∂M ∇²M
  /// + ∂U/∂A ∇²A; this adds that less the Gauss–Newton part (∇²θ by differences, hessians.h).
  void curvature(const Geometry& g, BlockSink& out) const override;
  void vertex_energies(const Geometry& g, std::vector<double>& per_vertex) const override;

 private:
  // M_v and A_v of every vertex into m_, a_.
  void vertex_sums(const Geometry& g) const;
  // The 1-ring gradients ∇M_v and ∇A_v.
  void ring_gradients(const Geometry& g, int v, double dM, double dA, LocalGradient& out) const;
  double kappa_, c0_;
  // Incident edges and faces of each vertex (compressed rows).
  std::vector<int> edge_begin_, edges_, face_begin_, faces_;
  mutable std::vector<double> m_, a_, dm_, da_;  // per vertex: M, A and ∂U/∂M, ∂U/∂A
};

}  // namespace rbc::energy

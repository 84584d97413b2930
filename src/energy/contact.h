#pragma once
// Self-avoidance (terms.contact, off unless a scene names it): a short-range repulsion between
// the parts of the membrane that are not neighbours on the mesh, U = Σ kc φ(d/δ) over the pairs
// closer than δ: a vertex and a face (d from the vertex to the triangle) and two edges (d between
// the segments), φ(s) = (1 − s)³/s. Two triangles can only begin to cross where a vertex meets a
// face or an edge meets an edge, so both kinds are needed. φ and its first two derivatives vanish
// at s = 1, so the term switches on smoothly (C²); it grows as 1/s towards contact. A face or edge
// is "another part" when none of its vertices is within two edges of the vertex (of either end of
// the edge): on a smooth surface those are at least ~3 edge lengths away, far beyond δ
// (docs/model.md §14).
#include <vector>

#include "energy/term.h"

namespace rbc::energy {

class Contact final : public Term {
 public:
  /// kc (ε) and the range δ (µm).
  Contact(const mesh::TriMesh& mesh, double kc, double range);
  Property property() const override { return Property::Contact; }
  LawKind law() const override { return LawKind::Barrier; }
  unsigned needs() const override { return geometry::kCoordinates; }
  double evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const override;
  LimitUsage limit_usage(const Geometry&) const override { return {}; }
  /// Each pair's kc φ″ ∇d∇dᵀ (φ″ > 0 inside the range) replaced by its dominating block diagonal,
  /// 4 kc φ″ ∇_a d ∇_a dᵀ on each of the pair's four vertices a: the pairs change as the shape
  /// does, the solvers' sparse patterns do not, and the diagonal keeps the preconditioner positive
  /// definite (Σ_a g_a·y_a)² ≤ 4 Σ_a (g_a·y_a)².
  void gauss_newton(const Geometry& g, BlockSink& out) const override;
  void vertex_energies(const Geometry& g, std::vector<double>& per_vertex) const override;
  /// 0.45 × the smallest pair distance (δ when none is in range): the distance of a pair changes by
  /// at most twice the largest vertex displacement, so no pair reaches d = 0 within such a step.
  /// A barrier alone does not stop a pushed sheet: steps jumped it (S III, 20 crossings); with
  /// vertex–face pairs alone, edges went through each other (3–55 crossings on the S IV map).
  double step_bound(const Geometry& g) const override;
  bool bounds_steps() const override { return true; }
  /// Pairs closer than δ at the geometry's coordinates.
  int pairs_in_range(const Geometry& g) const;

 private:
  // A vertex and a face, or two edges, closer than δ: d = |Σ_a weight_a x_(vertex_a)|, the
  // difference of the two nearest points, u its direction, so ∂d/∂x_(vertex_a) = weight_a u.
  struct Pair {
    int vertex[4];
    double weight[4];  // vertex–face: 1, −β; edge–edge: 1 − s, s, −(1 − t), −t
    double d, u[3];
  };
  // Calls f(pair) for every pair in range.
  template <class F>
  void for_each_pair(const Geometry& g, F&& f) const;
  double kc_, range_;
  std::vector<int> ring_begin_, ring_;  // per vertex: the vertices within two edges
  mutable double nearest_ = 0;          // the smallest pair distance (range_ if none) at nearest_at_
  mutable std::vector<double> nearest_at_;
};

}  // namespace rbc::energy

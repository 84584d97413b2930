#pragma once
// A term = a measure (δ per element, or one global δ) combined with a law U(δ) and a modulus.
// Element terms sum over the mesh's edges or faces; global terms hold one measure Q of the whole
// surface (A, V, ΔA, ΔA′) with δ = (Q − Q0)/N. One virtual call per term per evaluation; the element
// loop inside is monomorphic (term_templates.h). Which terms exist, and with which laws, is the
// registry's business (registry.h).
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "energy/law.h"
#include "energy/parameters.h"
#include "geometry/geometry.h"

namespace rbc::energy {

using geometry::Adjoint;
using geometry::Geometry;

/// The first element found outside its limits in a pure-law evaluation.
struct Violation {
  std::string term;
  int element = -1;  // −1 for a global term
  double delta = 0, lower = 0, upper = 0;
  // Set by an evaluation in which some element lay on its law's continuation (past the switch at
  // a fraction of a limit): only then can one lie past a limit with the energy still finite.
  bool continued = false;
};

/// Receives the 3×3 blocks (row-major) of a symmetric matrix coupling vertices a ≥ b; the
/// receiver decides the storage (full scalar matrix, isotropic vertex matrix, Ipopt's Hessian).
class BlockSink {
 public:
  virtual ~BlockSink() = default;
  virtual void add(int a, int b, const double* block) = 0;
  /// Adds w g gᵀ, g one element's gradient over `count` vertices (three values each), as its
  /// lower blocks. A receiver that keeps less than the blocks overrides it and skips forming them.
  virtual void add_outer(const int* vertex, const double* g, int count, double w) {
    for (int a = 0; a < count; ++a)
      for (int b = 0; b < count; ++b) {
        if (vertex[a] < vertex[b]) continue;
        double block[9];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) block[3 * i + j] = w * g[3 * a + i] * g[3 * b + j];
        add(vertex[a], vertex[b], block);
      }
  }
  /// A receiver may keep its sums in independent parts, each filled by its own range of
  /// elements, possibly on its own thread: part p takes the p-th of parts() contiguous ranges of
  /// every element term (term_templates.h), and the receiver adds the parts in their order. The
  /// number of parts is the receiver's, not the thread count's, so the sums are the same on any
  /// number of threads. One part (the default) is the serial loop, into this receiver.
  virtual int parts() const { return 1; }
  virtual BlockSink& part(int) { return *this; }
};

/// How close the elements of a term come to their limits: max of δ/δU (δ > 0) or δ/δL (δ < 0).
struct LimitUsage {
  double fraction = 0;  // 1 = at a limit; 0 for laws without limits
  int element = -1;
};

/// One global measure Q(x) of the surface and its gradient: what a global term penalises, and what
/// a constrained solver holds fixed instead (Ipopt's A = A0, V = V0).
class GlobalMeasure {
 public:
  virtual ~GlobalMeasure() = default;
  virtual Property property() const = 0;
  virtual unsigned needs() const = 0;
  virtual double value(const Geometry& g) const = 0;
  /// Overwrites out (3·#V) with ∇Q.
  virtual void gradient(const Geometry& g, std::span<double> out) const = 0;
};

class Term {
 public:
  virtual ~Term() = default;
  virtual Property property() const = 0;
  virtual LawKind law() const = 0;
  std::string name() const { return std::string(property_key(property())); }
  virtual unsigned needs() const = 0;
  /// U of this term at the geometry's coordinates. If adj is non-null, adds ∂U/∂(l, θ, a, V).
  /// If an element is outside its limits (pure law), returns +inf and fills *violation.
  virtual double evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const = 0;
  virtual LimitUsage limit_usage(const Geometry& g) const = 0;
  /// Adds the lower blocks (a ≥ b) of the term's sparse Gauss–Newton part: element terms
  /// Σ_e w_e U″(δ_e) ∇δ_e ∇δ_eᵀ (U″ clamped at 0), springs also w_e U′ ∇²δ_e where U′ > 0 (their
  /// tension stiffness, positive semi-definite); global terms only what their measure's own
  /// curvature adds element by element (the smoothed DIAD |θ|), their rank-one part being
  /// GlobalTerm::rank_one.
  virtual void gauss_newton(const Geometry& g, BlockSink& out) const = 0;
  /// Adds the rest of the exact ∇²U (lower blocks), so that gauss_newton plus curvature is the
  /// Hessian, for a term that states it; nothing otherwise. Indefinite in general: for Newton
  /// steps that need more than Gauss–Newton's (Ipopt on the fluid vesicle, docs/model.md §13).
  virtual void curvature(const Geometry&, BlockSink&) const {}
  /// The largest distance any vertex may move in one step from this geometry without breaking
  /// what the term guarantees (self-avoidance: no pair crosses within a step); +inf for the rest.
  virtual double step_bound(const Geometry&) const { return INFINITY; }
  /// Whether step_bound can be finite: the model asks before it brings its geometry up to x.
  virtual bool bounds_steps() const { return false; }
  /// Adds this term's energy per vertex (each element's energy shared equally by the vertices of
  /// its edge or face; a global term's spread in proportion to vertex area) for visualisation.
  virtual void vertex_energies(const Geometry& g, std::vector<double>& per_vertex) const = 0;
  /// The global interface of a global term; nullptr for element terms.
  virtual const class GlobalTerm* global() const { return nullptr; }
};

/// A global term seen as U(Q) of its measure Q, so that a solver can hold Q as a variable of its
/// own (as Ipopt does).
class GlobalTerm : public Term {
 public:
  const GlobalTerm* global() const final { return this; }
  virtual const GlobalMeasure& measure() const = 0;
  /// U and its first two derivatives in Q.
  virtual LawValue law_of_measure(double q) const = 0;
  /// Writes u = ∇δ (3·#V) and returns the Gauss–Newton weight U″(δ) ≥ 0.
  virtual double rank_one(const Geometry& g, std::span<double> u) const = 0;
  /// Width in θ of the measure's |θ| kink at θ_j = 0 (DIAD: its smoothing ϵ, 0 for the exact |θ|);
  /// negative for measures smooth in θ. Finite-difference steps must stay well inside it.
  virtual double kink_width() const { return -1; }
};

}  // namespace rbc::energy

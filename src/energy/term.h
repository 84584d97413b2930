#pragma once
// A term = a measure (δ per element, or one global δ) + a law U(δ) + per-element weights.
// One virtual call per term per evaluation; the element loop inside is monomorphic.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "energy/law.h"
#include "energy/measures.h"
#include "energy/parameters.h"

namespace rbc::energy {

/// The first element found outside its limits in a pure-law evaluation.
struct Violation {
  std::string term;
  int element = -1;  // −1 for a global term
  double delta = 0, lower = 0, upper = 0;
};

/// Receives the 3×3 blocks (row-major) of a symmetric matrix coupling vertices a ≥ b; the
/// receiver decides the storage (full scalar matrix, isotropic vertex matrix, Ipopt's Hessian).
class BlockSink {
 public:
  virtual ~BlockSink() = default;
  virtual void add(int a, int b, const double* block) = 0;
};

/// How close the elements of a term come to their limits: max of δ/δU (δ > 0) or δ/δL (δ < 0).
struct LimitUsage {
  double fraction = 0;  // 1 = at a limit; 0 for laws without limits
  int element = -1;
};

class Term {
 public:
  virtual ~Term() = default;
  virtual Property property() const = 0;
  virtual TermForm form() const = 0;
  std::string name() const { return std::string(property_key(property())); }
  virtual unsigned needs() const = 0;
  /// U of this term at the geometry's coordinates. If adj is non-null, adds ∂U/∂(l, θ, a, V).
  /// If an element is outside its limits (pure law), returns +inf and fills *violation.
  virtual double evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const = 0;
  virtual LimitUsage limit_usage(const Geometry& g) const = 0;
  /// Element terms: adds the lower blocks (a ≥ b) of Σ_e w_e U″(δ_e) ∇δ_e ∇δ_eᵀ (U″ clamped at 0).
  virtual void gauss_newton(const Geometry&, BlockSink&) const {}
  /// Global terms: writes u = ∇δ (3·#V) and returns the weight U″(δ) ≥ 0; element terms return −1.
  virtual double rank_one(const Geometry&, std::span<double>) const { return -1; }
  /// Global terms, seen as U(Q) of their measure Q (so a solver can hold Q as a variable of its
  /// own, as Ipopt does): Q(x), ∇Q (3·#V), and U with its first two derivatives in Q.
  virtual bool is_global() const { return false; }
  virtual double measure_value(const Geometry&) const { return 0; }
  virtual void measure_gradient(const Geometry&, std::span<double>) const {}
  virtual LawValue law_of_measure(double) const { return {}; }
  /// Adds this term's energy per vertex (each element's energy shared equally by the vertices of
  /// its edge or face; a global term's spread in proportion to vertex area) for visualisation.
  virtual void vertex_energies(const Geometry& g, std::vector<double>& per_vertex) const = 0;
  /// Width in θ of the term's |θ| kink at θ_j = 0 (DIAD: the smoothing ϵ, 0 for the exact |θ|);
  /// negative for terms smooth in θ. Finite-difference steps must stay well inside it.
  virtual double kink_width() const { return -1; }
};

/// Builds the term of one property in the form the parameters ask for; nullptr if it is off.
/// reference_x: the stress-free coordinates that define per-element references l0_j, a0_t.
std::unique_ptr<Term> make_term(Property prop, const ModelParams& p, const Geometry& reference, bool continued);

}  // namespace rbc::energy

#pragma once
// The physical parameters of a scene, always in simulation units (l = 1 µm, ε = 4.142e-21 J).
// Defaults are the paper's Table III bold values (docs/model.md §1.1). The config layer converts SI input
// and fills this struct; nothing below it knows about files.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "energy/law.h"

namespace rbc::energy {

/// The seven geometric properties of Tan's model, one energy term each, and the external terms a
/// scene may add (Load: a stretching force on two contact patches); registry.h lists them.
enum class Property { Spring, Bending, LocalArea, TotalArea, Volume, Ddad, Diad, Load, Contact };
inline constexpr int kPropertyCount = static_cast<int>(Property::Contact) + 1;
/// Config key of a property ("spring", "bending", …, "diad", "load", "contact").
std::string_view property_key(Property p);

/// What a scene's terms.X = "on" means: each property's classic law or its nonlinear one (registry.h).
enum class TermForm { Classic, Nonlinear };
enum class References { StressFree, Uniform };  // per-element l0_j, a0_t from the SFS, or l0, a0 for all
enum class BendingScale { TwoPi, Pi };          // docs/model.md §4.2: m_c = 2π l0/a0s, or π l0/a0s with 4× classic
// docs/model.md §4.2: [T]'s per-edge dihedral bending, or the per-vertex (Jülicher) form whose
// energy converges to Helfrich's (κ/2)∫(2H − c0)² dA under refinement.
enum class BendingDiscretisation { Dihedral, Vertex };
// docs/model.md §10: ADE k̂ fixed at the limits of reference targets (by default the discocyte's),
// from the stage's own (Eq. 28), or the hybrid: DDAD the stage's, DIAD the reference's.
enum class AdeKhat { Fixed, PerStage, Hybrid };
// l0, a0 of the coefficient formulas: the mesh's own (a0 = A0/#T, l0 the equilateral edge of that
// area; docs/model.md §2: that is how [T]'s 0.251, 0.0273 arise at 2562 vertices), or the given values.
enum class ElementSizes { Mesh, Given };

struct ModelParams {
  // The paper's seven on in their nonlinear form; external terms off until a scene names them.
  std::array<LawKind, kPropertyCount> law = default_laws();
  int n = 2;  // power n̂ of the nonlinear law
  References references = References::StressFree;
  BendingScale bending_scale = BendingScale::TwoPi;
  BendingDiscretisation bending_discretisation = BendingDiscretisation::Dihedral;
  AdeKhat ade_khat = AdeKhat::Fixed;
  double ade_khat_dA0 = 0.17, ade_khat_dA0_prime = 0.259;  // reference targets k̂ is fixed at (D's)

  // Moduli (ε/l², ε, ε/l², ε/l², ε/l³, ε, ε).
  double ks = 600, kb = 48, ka = 2.4e4, kA = 2.414e5, kv = 2.414e4, kad = 180, kad_prime = 180;
  // Limits of Table I.
  double alpha_L = 0.2, alpha_U = 2.5, beta_L = 0.05, beta_U = 15;
  // Geometry of the model (l, l², l³).
  double D0 = 0.002, A0 = 140, V0 = 93.48, dA0 = 0.17, dA0_prime = 0.259, m0 = 0;
  double l0 = 0.251, a0 = 0.0273;  // representative element sizes: coefficient formulas only
  ElementSizes element_sizes = ElementSizes::Mesh;
  double diad_smoothing = 0;   // ϵ of docs/model.md §6 (rad); 0 = exact |θ|
  double diad_corner = 0;      // the kink continuation's local smoothing width (rad); set by the solver only
  double continuation = 0.98;  // fraction of each limit beyond which the continued law is quadratic
  // Classic WLC–POW spring (docs/model.md §4.1).
  double wlc_x0 = 1.0 / 2.2;
  int pow_q = 1;
  // External load (docs/model.md §12): total force F (ε/l) pulling two contact patches apart
  // along the unit axis; a patch is a fraction of the vertices at each end of the reference
  // shape, or the vertices within contact_diameter/2 (l) of its extreme vertex when that is > 0.
  double load_force = 0;
  std::array<double, 3> load_axis = {1, 0, 0};
  double load_patch_fraction = 0.02, load_contact_diameter = 0;
  // Self-avoidance (docs/model.md §14): strength kc (ε) and range δ (l; 0 = half the reference
  // mesh's mean edge length).
  double kc = 1, contact_range = 0;

  LawKind law_of(Property p) const { return law[static_cast<int>(p)]; }
  bool on(Property p) const { return law_of(p) != LawKind::Off; }
  /// No in-plane elasticity (neither spring nor local area): a fluid membrane, which gets the vertex
  /// bending and the mesh regularisation by default (docs/model.md §13).
  bool fluid() const { return !on(Property::Spring) && !on(Property::LocalArea); }
  void set_law(Property p, LawKind k) { law[static_cast<int>(p)] = k; }

 private:
  static constexpr std::array<LawKind, kPropertyCount> default_laws() {
    std::array<LawKind, kPropertyCount> a{};
    a.fill(LawKind::Barrier);
    a[static_cast<int>(Property::Load)] = LawKind::Off;
    a[static_cast<int>(Property::Contact)] = LawKind::Off;
    return a;
  }
};

/// p with l0, a0 taken from a mesh of `faces` triangles when p.element_sizes is Mesh: the
/// coefficients then describe the same membrane at every resolution (with the given 0.251,
/// 0.0273 a level-5 mesh would carry 4× the shear modulus).
ModelParams with_element_sizes(const ModelParams& p, int faces);

/// One parameter problem, named by its config key, found before anything is computed.
struct ParamIssue {
  std::string key, message;
};
/// Every infeasible or meaningless setting (limits excluding the reference, non-positive moduli
/// of active terms, n̂ < 1, ΔA0 ≤ 0 for a nonlinear ADE term, …). Empty if the set is usable.
std::vector<ParamIssue> validate(const ModelParams& p);

/// Linear modulus K (Eq. 27), limits (Eqs. 21–26) and the coefficient k̂ (Eq. 28) of one property.
struct Coefficient {
  Property property;
  double K;             // ε
  double lower, upper;  // δL, δU
  double ratio() const { return 1.0 + 1.0 / (-lower * upper); }
  double khat(int n) const;
};
/// For the ADE terms the limits are the scene's (ΔA0, ΔA0′); K is the same either way, and k̂
/// follows `ade_khat` (see nonlinear_khat).
Coefficient coefficient(const ModelParams& p, Property prop);
/// k̂ used by the nonlinear term: K/r^n with this scene's limits, except for the ADE terms under
/// AdeKhat::Fixed (both) or Hybrid (DIAD only), where r comes from the limits of
/// (ade_khat_dA0, ade_khat_dA0_prime).
double nonlinear_khat(const ModelParams& p, Property prop);

/// Curvature scale m_c of the nonlinear bending variable δm = (m − m0)/m_c (docs/model.md §4.2).
double curvature_scale(const ModelParams& p);

}  // namespace rbc::energy

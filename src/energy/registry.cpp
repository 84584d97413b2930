#include "energy/registry.h"

#include <cmath>
#include <stdexcept>

#include "energy/contact.h"
#include "energy/load_patches.h"
#include "energy/term_templates.h"
#include "energy/vertex_bending.h"

namespace rbc::energy {
namespace {

using units::Dim;

// The laws the classic and nonlinear forms name, and the rest a scene may ask for. The
// quadratic law on a nonlinear measure is the barrier law's own linearisation, (K/2) δ².
constexpr LawKind kQuadraticOrBarrier[] = {LawKind::Quadratic, LawKind::Barrier};
constexpr LawKind kSpringLaws[] = {LawKind::Quadratic, LawKind::Barrier, LawKind::WlcPow};
constexpr LawKind kLinearOnly[] = {LawKind::Linear};
constexpr LawKind kBarrierOnly[] = {LawKind::Barrier};

// The law of kind k for a property with coefficient c: the classic quadratic (K/2) δ², or Tan's
// barrier with k̂ from Eq. 28 (under the ADE rule of model.ade_khat).
Law standard_law(LawKind k, Property prop, const ModelParams& p, const Coefficient& c, bool continued) {
  if (k == LawKind::Barrier)
    return BarrierLaw(nonlinear_khat(p, prop), c.lower, c.upper, p.n, continued, p.continuation);
  if (k == LawKind::Quadratic) return QuadraticLaw{c.K};
  throw std::invalid_argument("law '" + std::string(law_key(k)) + "' is not available for " +
                              std::string(property_key(prop)));
}

std::vector<double> edge_references(const ModelParams& p, const Geometry& ref) {
  std::vector<double> l0(ref.mesh().num_edges(), p.l0);
  if (p.references == References::StressFree)
    for (int j = 0; j < ref.mesh().num_edges(); ++j) l0[j] = ref.length(j);
  return l0;
}

std::vector<double> face_references(const ModelParams& p, const Geometry& ref) {
  std::vector<double> a0(ref.mesh().num_faces(), p.a0);
  if (p.references == References::StressFree)
    for (int t = 0; t < ref.mesh().num_faces(); ++t) a0[t] = ref.area(t);
  return a0;
}

// ---- one builder per property ---------------------------------------------------------------

std::unique_ptr<Term> spring(const ModelParams& p, const Geometry& ref, LawKind k, bool continued) {
  std::vector<double> l0 = edge_references(p, ref);
  if (k != LawKind::WlcPow)
    return std::make_unique<ElementTermOf<SpringStretch>>(
        Property::Spring, k, SpringStretch{std::move(l0)},
        standard_law(k, Property::Spring, p, info(Property::Spring).coefficient(p), continued), std::vector<double>{});
  // Classic WLC–POW: energy l0_j · w(δ) (law.h).
  std::vector<double> weight = l0;
  return std::make_unique<ElementTermOf<SpringStretch>>(
      Property::Spring, k, SpringStretch{std::move(l0)},
      WlcPowLaw(p.ks, p.l0, p.wlc_x0, p.pow_q, continued, p.continuation), std::move(weight));
}

std::unique_ptr<Term> local_area(const ModelParams& p, const Geometry& ref, LawKind k, bool continued) {
  std::vector<double> a0 = face_references(p, ref);
  if (k == LawKind::Barrier)
    return std::make_unique<ElementTermOf<TriangleStretch>>(
        Property::LocalArea, k, TriangleStretch{std::move(a0)},
        standard_law(k, Property::LocalArea, p, info(Property::LocalArea).coefficient(p), continued),
        std::vector<double>{});
  std::vector<double> weight = a0;  // ka (a − a0)²/(2 a0) = (ka a0/2) δ²
  return std::make_unique<ElementTermOf<TriangleStretch>>(Property::LocalArea, k, TriangleStretch{std::move(a0)},
                                                          QuadraticLaw{p.ka}, std::move(weight));
}

std::unique_ptr<Term> bending(const ModelParams& p, const Geometry& ref, LawKind k, bool continued) {
  // The vertex form has the quadratic (Helfrich) law only: validate() refuses any other.
  if (p.bending_discretisation == BendingDiscretisation::Vertex)
    return std::make_unique<VertexBending>(ref.mesh(), p.kb, p.m0);
  const int edges = ref.mesh().num_edges();
  if (k == LawKind::Barrier)
    return std::make_unique<ElementTermOf<EdgeCurvature>>(
        Property::Bending, k, EdgeCurvature{edges, p.m0, curvature_scale(p)},
        standard_law(k, Property::Bending, p, info(Property::Bending).coefficient(p), continued),
        std::vector<double>{});
  // Classic: (kb/2)(m − m0)² a^s under the 2π reading, 2 kb (m − m0)² a^s under the π reading.
  const double K = (p.bending_scale == BendingScale::TwoPi ? 1.0 : 4.0) * p.kb;
  return std::make_unique<ElementTermOf<BendingDensity>>(Property::Bending, k, BendingDensity{edges, p.m0},
                                                         QuadraticLaw{K}, std::vector<double>{});
}

// A global term: its measure, a standard law, and δ = (Q − target)/norm.
template <class M>
std::unique_ptr<Term> global_term(Property prop, M measure, const ModelParams& p, LawKind k, bool continued,
                                  double norm) {
  const PropertyInfo& i = info(prop);
  return std::make_unique<GlobalTermOf<M>>(
      prop, k, std::move(measure), standard_law(k, prop, p, i.coefficient(p), continued), p.*i.target.member, norm);
}

std::unique_ptr<Term> total_area(const ModelParams& p, const Geometry&, LawKind k, bool continued) {
  return global_term(Property::TotalArea, TotalAreaMeasure{}, p, k, continued, p.A0);
}
std::unique_ptr<Term> volume(const ModelParams& p, const Geometry&, LawKind k, bool continued) {
  return global_term(Property::Volume, VolumeMeasure{}, p, k, continued, p.V0);
}
std::unique_ptr<Term> ddad(const ModelParams& p, const Geometry&, LawKind k, bool continued) {
  return global_term(Property::Ddad, DdadMeasure{p.D0}, p, k, continued, p.A0);
}
std::unique_ptr<Term> diad(const ModelParams& p, const Geometry&, LawKind k, bool continued) {
  return global_term(Property::Diad, DiadMeasure{p.D0, p.diad_smoothing, p.diad_corner}, p, k, continued, p.A0);
}

// The load: U = −F S with S the separation of the contact patches along the axis, chosen on the
// reference shape so that every force of a study pulls on the same vertices.
PatchSeparation patch_separation(const ModelParams& p, const Geometry& ref) {
  ContactPatches c = contact_patches(ref.x(), p.load_axis, p.load_patch_fraction, p.load_contact_diameter);
  return PatchSeparation{std::move(c.plus), std::move(c.minus), p.load_axis};
}
std::unique_ptr<Term> load(const ModelParams& p, const Geometry& ref, LawKind k, bool) {
  return std::make_unique<GlobalTermOf<PatchSeparation>>(Property::Load, k, patch_separation(p, ref),
                                                         LinearLaw{-p.load_force}, 0.0, 1.0);
}

std::unique_ptr<Term> contact(const ModelParams& p, const Geometry& ref, LawKind, bool) {
  return std::make_unique<Contact>(ref.mesh(), p.kc, p.contact_range > 0 ? p.contact_range : 0.5 * ref.mean_length());
}

template <class M>
std::unique_ptr<GlobalMeasure> bare(Property prop, M m) {
  return std::make_unique<GlobalMeasureOf<M>>(prop, std::move(m));
}

// ---- the table ------------------------------------------------------------------------------
// K (Eq. 27) and limits (Eqs. 21–26; docs/model.md §4.6, §5.2). The ADE limits are multiples of
// the scene's targets; A0 normalises δΔA, not ΔA0 (only then does Table II come out).

const PropertyInfo kTable[] = {
    {.property = Property::Spring,
     .key = "spring",
     .global = false,
     .classic = LawKind::WlcPow,
     .nonlinear = LawKind::Barrier,
     .laws = kSpringLaws,
     .modulus = {"moduli.ks", "shear modulus ks", Dim::Stiffness, &ModelParams::ks},
     .coefficient =
         [](const ModelParams& p) {
           return Coefficient{Property::Spring, 4 / std::sqrt(3.0) * p.ks * p.l0 * p.l0, p.alpha_L - 1, p.alpha_U - 1};
         },
     .make = spring},
    {.property = Property::Bending,
     .key = "bending",
     .global = false,
     .classic = LawKind::Quadratic,
     .nonlinear = LawKind::Barrier,
     .laws = kQuadraticOrBarrier,
     .modulus = {"moduli.kb", "bending modulus kb", Dim::Energy, &ModelParams::kb},
     .coefficient =
         [](const ModelParams& p) {
           return Coefficient{Property::Bending, 8 * std::sqrt(3.0) * M_PI * M_PI * p.kb, -p.alpha_U, p.alpha_U};
         },
     .make = bending},
    {.property = Property::LocalArea,
     .key = "local_area",
     .global = false,
     .classic = LawKind::Quadratic,
     .nonlinear = LawKind::Barrier,
     .laws = kQuadraticOrBarrier,
     .modulus = {"moduli.ka", "local (triangle) area modulus ka", Dim::Stiffness, &ModelParams::ka},
     .coefficient =
         [](const ModelParams& p) {
           return Coefficient{Property::LocalArea, p.ka * p.a0, p.alpha_L * p.alpha_L - 1, p.alpha_U * p.alpha_U - 1};
         },
     .make = local_area},
    {.property = Property::TotalArea,
     .key = "total_area",
     .global = true,
     .classic = LawKind::Quadratic,
     .nonlinear = LawKind::Barrier,
     .laws = kQuadraticOrBarrier,
     .modulus = {"moduli.kA", "total area modulus kA", Dim::Stiffness, &ModelParams::kA},
     .target = {"targets.A0", "target total area", Dim::Area, &ModelParams::A0},
     .coefficient =
         [](const ModelParams& p) {
           return Coefficient{Property::TotalArea, p.kA * p.A0, p.alpha_L * p.alpha_L - 1, p.alpha_U * p.alpha_U - 1};
         },
     .make = total_area,
     .make_measure = [](const ModelParams&) { return bare(Property::TotalArea, TotalAreaMeasure{}); }},
    {.property = Property::Volume,
     .key = "volume",
     .global = true,
     .classic = LawKind::Quadratic,
     .nonlinear = LawKind::Barrier,
     .laws = kQuadraticOrBarrier,
     .modulus = {"moduli.kv", "volume modulus kv", Dim::Pressure, &ModelParams::kv},
     .target = {"targets.V0", "target volume", Dim::Volume, &ModelParams::V0},
     .coefficient =
         [](const ModelParams& p) {
           const double aL = p.alpha_L, aU = p.alpha_U;
           return Coefficient{Property::Volume, p.kv * p.V0, aL * aL * aL - 1, aU * aU * aU - 1};
         },
     .make = volume,
     .make_measure = [](const ModelParams&) { return bare(Property::Volume, VolumeMeasure{}); }},
    {.property = Property::Ddad,
     .key = "ddad",
     .global = true,
     .classic = LawKind::Quadratic,
     .nonlinear = LawKind::Barrier,
     .laws = kQuadraticOrBarrier,
     .modulus = {"moduli.kad", "direction-dependent area-difference (DDAD) modulus kad", Dim::Energy,
                 &ModelParams::kad},
     .target = {"targets.dA0", "target area difference ΔA0 (DDAD)", Dim::Area, &ModelParams::dA0},
     .coefficient =
         [](const ModelParams& p) {
           return Coefficient{Property::Ddad, M_PI * p.kad * p.A0 / (p.D0 * p.D0), (p.beta_L - 1) * p.dA0 / p.A0,
                              (p.beta_U - 1) * p.dA0 / p.A0};
         },
     .make = ddad,
     .make_measure = [](const ModelParams& p) { return bare(Property::Ddad, DdadMeasure{p.D0}); }},
    {.property = Property::Diad,
     .key = "diad",
     .global = true,
     .classic = LawKind::Quadratic,
     .nonlinear = LawKind::Barrier,
     .laws = kQuadraticOrBarrier,
     .modulus = {"moduli.kad_prime", "direction-independent area-difference (DIAD) modulus kad_prime", Dim::Energy,
                 &ModelParams::kad_prime},
     .target = {"targets.dA0_prime", "target area difference ΔA0′ (DIAD)", Dim::Area, &ModelParams::dA0_prime},
     .coefficient =
         [](const ModelParams& p) {
           return Coefficient{Property::Diad, M_PI * p.kad_prime * p.A0 / (p.D0 * p.D0),
                              (p.beta_L - 1) * p.dA0_prime / p.A0, (p.beta_U - 1) * p.dA0_prime / p.A0};
         },
     .make = diad,
     .make_measure =
         [](const ModelParams& p) {
           return bare(Property::Diad, DiadMeasure{p.D0, p.diad_smoothing, p.diad_corner});
         }},
    {.property = Property::Load,
     .key = "load",
     .global = true,
     .classic = LawKind::Linear,
     .nonlinear = LawKind::Linear,
     .laws = kLinearOnly,
     .modulus = {"load.force", "total stretching force F on each contact patch (pN: 1 pN = 241.43 ε/µm)", Dim::Force,
                 &ModelParams::load_force},
     // No linear modulus or limits: a constant force has none (docs/model.md §12).
     .coefficient =
         [](const ModelParams&) {
           return Coefficient{Property::Load, 0, -kInf, kInf};
         },
     .make = load,
     .external = true},
    {.property = Property::Contact,
     .key = "contact",
     .global = false,
     .classic = LawKind::Barrier,
     .nonlinear = LawKind::Barrier,
     .laws = kBarrierOnly,
     .modulus = {"moduli.kc", "self-avoidance strength kc of U = kc (1 − d/δ)³/(d/δ) per close pair", Dim::Energy,
                 &ModelParams::kc},
     // Not one of [T]'s terms: no modulus K or limits.
     .coefficient =
         [](const ModelParams&) {
           return Coefficient{Property::Contact, 0, -kInf, kInf};
         },
     .make = contact,
     .external = true},
};
static_assert(std::size(kTable) == kPropertyCount, "one registry entry per Property");

constexpr std::pair<LawKind, std::string_view> kLawKeys[] = {{LawKind::Off, "off"},
                                                             {LawKind::Quadratic, "quadratic"},
                                                             {LawKind::Barrier, "barrier"},
                                                             {LawKind::WlcPow, "wlc_pow"},
                                                             {LawKind::Linear, "linear"}};

}  // namespace

bool PropertyInfo::allows(LawKind k) const {
  for (LawKind l : laws)
    if (l == k) return true;
  return false;
}

std::span<const PropertyInfo> properties() {
  return kTable;
}

const PropertyInfo& info(Property p) {
  const PropertyInfo& i = kTable[static_cast<int>(p)];
  if (i.property != p) throw std::logic_error("registry out of Property order");
  return i;
}

std::string_view property_key(Property p) {
  return info(p).key;
}

Coefficient coefficient(const ModelParams& p, Property prop) {
  return info(prop).coefficient(p);
}

std::string_view law_key(LawKind k) {
  for (const auto& [kind, key] : kLawKeys)
    if (kind == k) return key;
  return "?";
}

bool law_from_word(const PropertyInfo& i, std::string_view w, TermForm form, LawKind& out) {
  if (w == "on") w = form == TermForm::Classic ? "classic" : "nonlinear";
  if (w == "classic") return out = i.classic, true;
  if (w == "nonlinear") return out = i.nonlinear, true;
  if (w == "off") return out = LawKind::Off, true;
  for (const auto& [kind, key] : kLawKeys)
    if (key == w && i.allows(kind)) return out = kind, true;
  return false;
}

void set_form(ModelParams& p, Property prop, TermForm form) {
  p.set_law(prop, form == TermForm::Classic ? info(prop).classic : info(prop).nonlinear);
}

void set_form(ModelParams& p, TermForm form) {
  for (const PropertyInfo& i : properties())
    if (!i.external) set_form(p, i.property, form);
}

std::unique_ptr<Term> make_term(Property prop, const ModelParams& p, const Geometry& ref, bool continued) {
  const LawKind k = p.law_of(prop);
  if (k == LawKind::Off) return nullptr;
  const PropertyInfo& i = info(prop);
  if (!i.allows(k))
    throw std::invalid_argument("terms." + std::string(i.key) + ": law '" + std::string(law_key(k)) +
                                "' is not available for this property");
  return i.make(p, ref, k, continued);
}

}  // namespace rbc::energy

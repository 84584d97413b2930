#pragma once
// The registry of properties: for each of the model's geometric properties its config key, its
// measure (element or global), the laws it may take, what "classic" and "nonlinear" mean for it,
// its modulus and target keys, its linear coefficients (Eqs. 21–27), and how its term is built.
// The config schema, the model and the tests iterate over this table, so a new property is a
// measure (measures.h), its parameters (parameters.h) and one entry here (registry.cpp).
#include <memory>
#include <span>
#include <string_view>

#include "energy/term.h"
#include "util/units.h"

namespace rbc::energy {

/// One configurable number of a property (its modulus, or a global property's target).
struct ParamKey {
  std::string_view key, doc;  // "moduli.ks", "shear modulus ks"
  units::Dim dim = units::Dim::None;
  double ModelParams::*member = nullptr;
};

struct PropertyInfo {
  Property property;
  std::string_view key;  // terms.<key>, and the term's name in every output
  bool global;           // one measure of the whole surface (A, V, ΔA, ΔA′) or one per element
  LawKind classic, nonlinear;
  std::span<const LawKind> laws;  // the laws a scene may name for it
  ParamKey modulus;
  ParamKey target = {};  // global properties only (key empty otherwise)
  /// K (Eq. 27) and the limits δL, δU (Eqs. 21–26) at the scene's parameters.
  Coefficient (*coefficient)(const ModelParams& p);
  /// The term with `law` (one of `laws`). reference: the stress-free geometry that defines the
  /// per-element references l0_j, a0_t; continued: the line-search-safe form of limited laws.
  std::unique_ptr<Term> (*make)(const ModelParams& p, const Geometry& reference, LawKind law, bool continued);
  /// Global properties: the bare measure Q (nullptr for element properties).
  std::unique_ptr<GlobalMeasure> (*make_measure)(const ModelParams& p) = nullptr;
  /// An external term (a load): not one of the paper's properties, so not set by model.form, off
  /// unless a scene names it, and its "modulus" (a force) may take any value.
  bool external = false;

  bool allows(LawKind k) const;
};

/// Every property, in Property order.
std::span<const PropertyInfo> properties();
const PropertyInfo& info(Property p);

/// Config spelling of a law ("quadratic", "barrier", "wlc_pow"; "off" for LawKind::Off).
std::string_view law_key(LawKind k);
/// The law a terms.<key> word names for a property: on (the scene's model.form), off, classic,
/// nonlinear, or a law's own name; false if the word is not one the property accepts.
bool law_from_word(const PropertyInfo& info, std::string_view word, TermForm form, LawKind& out);

/// Sets every property's law to its classic or nonlinear one (external terms keep theirs).
void set_form(ModelParams& p, TermForm form);
void set_form(ModelParams& p, Property prop, TermForm form);

/// The term of one property with the law the parameters ask for; nullptr if it is off.
std::unique_ptr<Term> make_term(Property prop, const ModelParams& p, const Geometry& reference, bool continued);

}  // namespace rbc::energy

#include "energy/parameters.h"

#include <string>

#include "energy/registry.h"

#include <cmath>

namespace rbc::energy {

double Coefficient::khat(int n) const {
  return K / std::pow(ratio(), n);
}

double curvature_scale(const ModelParams& p) {
  const double a0s = p.l0 * p.l0 / (2 * std::sqrt(3.0));  // equilateral edge area
  return (p.bending_scale == BendingScale::TwoPi ? 2 * M_PI : M_PI) * p.l0 / a0s;
}

double nonlinear_khat(const ModelParams& p, Property prop) {
  const bool fixed = (p.ade_khat == AdeKhat::Fixed && (prop == Property::Ddad || prop == Property::Diad)) ||
                     (p.ade_khat == AdeKhat::Hybrid && prop == Property::Diad);
  if (fixed) {
    ModelParams d = p;
    d.dA0 = p.ade_khat_dA0;
    d.dA0_prime = p.ade_khat_dA0_prime;
    return coefficient(d, prop).khat(p.n);
  }
  return coefficient(p, prop).khat(p.n);
}

ModelParams with_element_sizes(const ModelParams& p, int faces) {
  if (p.element_sizes != ElementSizes::Mesh || faces <= 0) return p;
  ModelParams q = p;
  q.a0 = p.A0 / faces;
  q.l0 = std::sqrt(4 * q.a0 / std::sqrt(3.0));
  return q;
}

std::vector<ParamIssue> validate(const ModelParams& p) {
  std::vector<ParamIssue> out;
  auto need = [&out](bool ok, const char* key, std::string msg) {
    if (!ok) out.push_back({key, std::move(msg)});
  };
  auto on = [&p](Property q) { return p.on(q); };
  auto nonlinear = [&p](Property q) { return p.law_of(q) == LawKind::Barrier; };
  auto any_nonlinear = [&]() {
    for (const PropertyInfo& i : properties())
      if (nonlinear(i.property)) return true;
    return false;
  };
  const auto v = [](double x) { return std::to_string(x); };
  need(!any_nonlinear() || p.n >= 1, "model.n", "the power n̂ must be an integer >= 1, got " + std::to_string(p.n));
  if (any_nonlinear()) {
    need(p.alpha_L > 0 && p.alpha_L < 1, "limits.alpha_L",
         "alpha_L = " + v(p.alpha_L) + " must lie in (0, 1): the reference state must be inside the lower limit");
    need(p.alpha_U > 1, "limits.alpha_U",
         "alpha_U = " + v(p.alpha_U) + " must be > 1: the reference state must be inside the upper limit");
    need(p.beta_L > 0 && p.beta_L < 1, "limits.beta_L",
         "beta_L = " + v(p.beta_L) + " must lie in (0, 1): the target area difference must be inside its limits");
    need(p.beta_U > 1, "limits.beta_U",
         "beta_U = " + v(p.beta_U) + " must be > 1: the target area difference must be inside its limits");
  }
  for (const PropertyInfo& i : properties())
    need(!on(i.property) || i.external || p.*i.modulus.member > 0, i.modulus.key.data(),
         std::string(i.modulus.doc) + " must be > 0 (or switch terms." + std::string(i.key) + " off)");
  need(!nonlinear(Property::Ddad) || p.dA0 > 0, "targets.dA0",
       "the nonlinear DDAD term needs dA0 > 0 (its limits are multiples of dA0), got " + v(p.dA0));
  need(!nonlinear(Property::Diad) || p.dA0_prime > 0, "targets.dA0_prime",
       "the nonlinear DIAD term needs dA0_prime > 0 (its limits are multiples of dA0_prime), got " + v(p.dA0_prime));
  need(p.ade_khat == AdeKhat::PerStage || (p.ade_khat_dA0 > 0 && p.ade_khat_dA0_prime > 0), "model.ade_khat_dA0",
       "ade_khat = \"fixed\" needs positive ade_khat_dA0 and ade_khat_dA0_prime");
  need(p.A0 > 0, "targets.A0", "target area A0 must be > 0");
  need(p.V0 > 0, "targets.V0", "target volume V0 must be > 0");
  if (p.A0 > 0 && p.V0 > 0) {
    const double R0 = std::sqrt(p.A0 / (4 * M_PI)), vmax = 4.0 / 3.0 * M_PI * R0 * R0 * R0;
    need(p.V0 < vmax, "targets.V0",
         "V0 = " + v(p.V0) + " exceeds the volume of a sphere of area A0 (" + v(vmax) + "): no closed shape has it");
  }
  need(p.D0 > 0, "model.D0", "leaflet distance D0 must be > 0");
  need(p.l0 > 0, "model.l0", "representative spring length l0 must be > 0");
  need(p.a0 > 0, "model.a0", "representative triangle area a0 must be > 0");
  need(p.continuation > 0.5 && p.continuation < 1, "model.continuation",
       "continuation fraction must lie in (0.5, 1), got " + v(p.continuation));
  need(p.bending_discretisation == BendingDiscretisation::Dihedral || p.law_of(Property::Bending) == LawKind::Off ||
           p.law_of(Property::Bending) == LawKind::Quadratic,
       "terms.bending",
       "the vertex bending discretisation (model.bending_discretisation = \"vertex\") has the classic (Helfrich) law "
       "only: set terms.bending = \"classic\"");
  need(p.diad_smoothing >= 0, "model.diad_smoothing", "DIAD smoothing must be >= 0");
  need(p.wlc_x0 > 0 && p.wlc_x0 < 1, "spring.x0", "WLC x0 = l0/lmax must lie in (0, 1)");
  need(p.pow_q >= 1, "spring.q", "POW exponent q must be >= 1");
  if (on(Property::Contact)) {
    need(p.kc > 0, "moduli.kc", "the contact strength kc must be > 0, got " + v(p.kc));
    need(p.contact_range >= 0, "model.contact_range", "the contact range must be >= 0 (0: half the mean edge)");
  }
  if (on(Property::Load)) {
    need(std::isfinite(p.load_force), "load.force", "the force must be finite");
    const auto& e = p.load_axis;
    need(std::abs(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] - 1) < 1e-12, "load.axis", "the axis must be a unit vector");
    need(p.load_contact_diameter > 0 || (p.load_patch_fraction > 0 && p.load_patch_fraction < 0.5),
         "load.patch_fraction",
         "the fraction of vertices in each patch must lie in (0, 0.5), got " + v(p.load_patch_fraction));
  }
  return out;
}

}  // namespace rbc::energy

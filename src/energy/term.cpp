#include "energy/term.h"

#include <algorithm>
#include <cmath>

#include "util/parallel.h"

namespace rbc::energy {
namespace {

double usage(double d, double lo, double hi) {
  if (d > 0 && std::isfinite(hi)) return d / hi;
  if (d < 0 && std::isfinite(lo)) return d / lo;
  return 0;
}

double law_lower(const Law& law) {
  return std::visit([](const auto& l) { return l.lower(); }, law);
}
double law_upper(const Law& law) {
  return std::visit([](const auto& l) { return l.upper(); }, law);
}

template <class M>
class ElementTerm final : public Term {
 public:
  ElementTerm(Property p, TermForm f, M measure, Law law, std::vector<double> weight)
      : prop_(p), form_(f), measure_(std::move(measure)), law_(std::move(law)), weight_(std::move(weight)) {}
  Property property() const override { return prop_; }
  TermForm form() const override { return form_; }
  unsigned needs() const override { return M::needs; }

  double evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const override {
    return std::visit([&](const auto& law) { return run(law, g, adj, violation); }, law_);
  }

  void vertex_energies(const Geometry& g, std::vector<double>& pv) const override {
    for (int e = 0; e < measure_.count(); ++e) {
      const double u = weight(e) * energy::evaluate(law_, measure_.delta(g, e)).u;
      if constexpr (M::on_faces) {
        for (int v : g.mesh().faces()[e]) pv[v] += u / 3;
      } else {
        pv[g.mesh().edges()[e].v1] += u / 2;
        pv[g.mesh().edges()[e].v2] += u / 2;
      }
    }
  }

  void gauss_newton(const Geometry& g, BlockSink& out) const override {
    for (int e = 0; e < measure_.count(); ++e) {
      const double w = weight(e) * std::max(0.0, energy::evaluate(law_, measure_.delta(g, e)).d2u);
      if (w == 0) continue;
      LocalGradient lg;
      LocalGradientSink sink{g, lg};
      measure_.chain(g, e, 1.0, sink);
      for (int a = 0; a < lg.count; ++a)
        for (int b = 0; b < lg.count; ++b) {
          if (lg.vertex[a] < lg.vertex[b]) continue;
          double block[9];
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) block[3 * i + j] = w * lg.value[3 * a + i] * lg.value[3 * b + j];
          out.add(lg.vertex[a], lg.vertex[b], block);
        }
    }
  }

  LimitUsage limit_usage(const Geometry& g) const override {
    LimitUsage u;
    const double lo = law_lower(law_), hi = law_upper(law_);
    for (int e = 0; e < measure_.count(); ++e) {
      const double f = usage(measure_.delta(g, e), lo, hi);
      if (f > u.fraction) u = {f, e};
    }
    return u;
  }

 private:
  // Each element writes only its own adjoint entries, so the loop may run in parallel; an
  // element past a limit makes the sum +inf, and the first such element is then named.
  template <class L>
  double run(const L& law, const Geometry& g, Adjoint* adj, Violation* violation) const {
    const double energy = parallel::sum(measure_.count(), g.parallel(), [&](int e) {
      const LawValue v = law(measure_.delta(g, e));
      if (!std::isfinite(v.u)) return kInf;
      const double w = weight(e);
      if (adj) {
        AdjointSink sink{*adj};
        measure_.chain(g, e, w * v.du, sink);
      }
      return w * v.u;
    });
    if (std::isfinite(energy)) return energy;
    for (int e = 0; e < measure_.count(); ++e)
      if (const double d = measure_.delta(g, e); !std::isfinite(law(d).u)) {
        if (violation) *violation = {name(), e, d, law.lower(), law.upper()};
        break;
      }
    return kInf;
  }

  double weight(int e) const { return weight_.empty() ? 1.0 : weight_[e]; }

  Property prop_;
  TermForm form_;
  M measure_;
  Law law_;
  std::vector<double> weight_;  // empty: all 1
};

template <class M>
class GlobalTerm final : public Term {
 public:
  GlobalTerm(Property p, TermForm f, M measure, Law law, double target, double norm)
      : prop_(p), form_(f), measure_(std::move(measure)), law_(std::move(law)), target_(target), norm_(norm) {}
  Property property() const override { return prop_; }
  TermForm form() const override { return form_; }
  unsigned needs() const override { return M::needs; }

  double evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const override {
    const double d = delta(g);
    const LawValue v = energy::evaluate(law_, d);
    if (!std::isfinite(v.u)) {
      if (violation) *violation = {name(), -1, d, law_lower(law_), law_upper(law_)};
      return kInf;
    }
    if (adj) {
      AdjointSink sink{*adj};
      measure_.chain(g, v.du / norm_, sink);
    }
    return v.u;
  }

  LimitUsage limit_usage(const Geometry& g) const override {
    return {usage(delta(g), law_lower(law_), law_upper(law_)), -1};
  }

  void vertex_energies(const Geometry& g, std::vector<double>& pv) const override {
    const double u = energy::evaluate(law_, delta(g)).u, A = g.total_area();
    for (int t = 0; t < g.mesh().num_faces(); ++t)
      for (int v : g.mesh().faces()[t]) pv[v] += u * g.area(t) / (3 * A);
  }

  double rank_one(const Geometry& g, std::span<double> u) const override {
    measure_gradient(g, u);
    for (double& v : u) v /= norm_;
    return std::max(0.0, energy::evaluate(law_, delta(g)).d2u);
  }

  // The smoothed |θ| of the DIAD term adds U′·D0 l_j |θ_j|″_ϵ ∇θ_j∇θ_jᵀ per edge to ∇²U: large
  // (∝ 1/ϵ) near θ = 0 and positive where ΔA′ > ΔA0′. Its positive part goes into the blocks.
  void gauss_newton(const Geometry& g, BlockSink& out) const override {
    if constexpr (requires { measure_.eps; }) {
      if (measure_.eps <= 0) return;
      const double c = energy::evaluate(law_, delta(g)).du / norm_;
      if (c <= 0) return;
      for (int j = 0; j < g.mesh().num_edges(); ++j) {
        const double t = g.angle(j), e2 = measure_.eps * measure_.eps;
        const double w = c * measure_.D0 * g.length(j) * e2 / std::pow(t * t + e2, 1.5);
        if (w < 1e-12) continue;
        double k[12];
        g.angle_gradient(j, k);
        const mesh::Edge& E = g.mesh().edges()[j];
        const int v[4] = {E.v1, E.v2, E.w3, E.w4};
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            if (v[a] < v[b]) continue;
            double block[9];
            for (int i = 0; i < 3; ++i)
              for (int jj = 0; jj < 3; ++jj) block[3 * i + jj] = w * k[3 * a + i] * k[3 * b + jj];
            out.add(v[a], v[b], block);
          }
      }
    }
  }

  bool is_global() const override { return true; }
  double measure_value(const Geometry& g) const override { return measure_.value(g); }
  void measure_gradient(const Geometry& g, std::span<double> out) const override {
    Adjoint adj;
    adj.reset(g.mesh());
    AdjointSink sink{adj};
    measure_.chain(g, 1.0, sink);
    std::fill(out.begin(), out.end(), 0.0);
    g.backprop(adj, out);
  }
  LawValue law_of_measure(double q) const override {
    const LawValue v = energy::evaluate(law_, (q - target_) / norm_);
    return {v.u, v.du / norm_, v.d2u / (norm_ * norm_)};
  }
  double kink_width() const override {
    if constexpr (requires { measure_.eps; }) return measure_.eps;
    return -1;
  }

 private:
  double delta(const Geometry& g) const { return (measure_.value(g) - target_) / norm_; }
  Property prop_;
  TermForm form_;
  M measure_;
  Law law_;
  double target_, norm_;
};

}  // namespace

std::unique_ptr<Term> make_term(Property prop, const ModelParams& p, const Geometry& ref, bool continued) {
  const TermForm form = p.form_of(prop);
  if (form == TermForm::Off) return nullptr;
  const bool nonlinear = form == TermForm::Nonlinear;
  const Coefficient c = coefficient(p, prop);
  // Built only for the nonlinear form: a classic term may legitimately have limits a barrier refuses.
  auto barrier = [&]() -> Law {
    return BarrierLaw(nonlinear_khat(p, prop), c.lower, c.upper, p.n, continued, p.continuation);
  };
  auto law = [&]() -> Law { return nonlinear ? barrier() : Law(QuadraticLaw{c.K}); };
  const mesh::TriMesh& mesh = ref.mesh();
  const bool uniform = p.references == References::Uniform;
  switch (prop) {
    case Property::Spring: {
      std::vector<double> l0(mesh.num_edges(), p.l0);
      if (!uniform)
        for (int j = 0; j < mesh.num_edges(); ++j) l0[j] = ref.length(j);
      if (nonlinear)
        return std::make_unique<ElementTerm<SpringStretch>>(prop, form, SpringStretch{l0}, barrier(),
                                                            std::vector<double>{});
      // Classic WLC–POW: energy l0_j · w(δ).
      const Law wlc = WlcPowLaw(p.ks, p.l0, p.wlc_x0, p.pow_q, continued, p.continuation);
      std::vector<double> weight = l0;
      return std::make_unique<ElementTerm<SpringStretch>>(prop, form, SpringStretch{std::move(l0)}, wlc,
                                                          std::move(weight));
    }
    case Property::LocalArea: {
      std::vector<double> a0(mesh.num_faces(), p.a0);
      if (!uniform)
        for (int t = 0; t < mesh.num_faces(); ++t) a0[t] = ref.area(t);
      if (nonlinear)
        return std::make_unique<ElementTerm<TriangleStretch>>(prop, form, TriangleStretch{a0}, barrier(),
                                                              std::vector<double>{});
      std::vector<double> weight = a0;  // ka (a − a0)²/(2 a0) = (ka a0/2) δ²
      return std::make_unique<ElementTerm<TriangleStretch>>(prop, form, TriangleStretch{std::move(a0)},
                                                            QuadraticLaw{p.ka}, std::move(weight));
    }
    case Property::Bending: {
      if (nonlinear)
        return std::make_unique<ElementTerm<EdgeCurvature>>(
            prop, form, EdgeCurvature{mesh.num_edges(), p.m0, curvature_scale(p)}, barrier(), std::vector<double>{});
      // Helfrich-consistent (kb/2)(m − m0)² a^s, or the literal-limit reading 2 kb (m − m0)² a^s.
      const double K = (p.bending_scale == BendingScale::TwoPi ? 1.0 : 4.0) * p.kb;
      return std::make_unique<ElementTerm<BendingDensity>>(prop, form, BendingDensity{mesh.num_edges(), p.m0},
                                                           QuadraticLaw{K}, std::vector<double>{});
    }
    case Property::TotalArea:
      return std::make_unique<GlobalTerm<TotalAreaMeasure>>(prop, form, TotalAreaMeasure{}, law(), p.A0, p.A0);
    case Property::Volume:
      return std::make_unique<GlobalTerm<VolumeMeasure>>(prop, form, VolumeMeasure{}, law(), p.V0, p.V0);
    case Property::Ddad:
      return std::make_unique<GlobalTerm<DdadMeasure>>(prop, form, DdadMeasure{p.D0}, law(), p.dA0, p.A0);
    case Property::Diad:
      return std::make_unique<GlobalTerm<DiadMeasure>>(prop, form, DiadMeasure{p.D0, p.diad_smoothing}, law(),
                                                       p.dA0_prime, p.A0);
  }
  return nullptr;
}

}  // namespace rbc::energy

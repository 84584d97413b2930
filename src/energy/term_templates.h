#pragma once
// The two term templates: a law over the elements of a measure (ElementTermOf), or over one
// global measure (GlobalTermOf). The registry (registry.cpp) instantiates them, one per property;
// the element loop inside is monomorphic, so one virtual call per term per evaluation remains.
#include <algorithm>
#include <atomic>
#include <cmath>

#include "energy/measures.h"
#include "energy/term.h"
#include "util/parallel.h"

namespace rbc::energy {

namespace detail {
inline double usage(double d, double lo, double hi) {
  if (d > 0 && std::isfinite(hi)) return d / hi;
  if (d < 0 && std::isfinite(lo)) return d / lo;
  return 0;
}
inline double law_lower(const Law& law) {
  return std::visit([](const auto& l) { return l.lower(); }, law);
}
inline double law_upper(const Law& law) {
  return std::visit([](const auto& l) { return l.upper(); }, law);
}
// Whether δ lies on the law's continuation (laws without limits have none).
template <class L>
bool on_continuation(const L& law, double d) {
  if constexpr (requires { law.continuation(); })
    return law.continuation().extends(d);
  else
    return false;
}
// U and U′ of a batch of δ, and whether any lay on the law's continuation: in SIMD lanes where the
// law offers it (BarrierLaw::values), else one at a time.
template <class L>
bool values(const L& law, const double* d, int m, double* u, double* du) {
  if constexpr (requires { law.values(d, m, u, du); }) {
    return law.values(d, m, u, du);
  } else {
    bool extended = false;
    for (int i = 0; i < m; ++i) {
      const LawValue v = law(d[i]);
      u[i] = v.u, du[i] = v.du;
      extended |= on_continuation(law, d[i]);
    }
    return extended;
  }
}
// Adds w ∇δ∇δᵀ over the vertices of one element's local gradient, lower blocks only.
inline void add_outer(const LocalGradient& lg, double w, BlockSink& out) {
  out.add_outer(lg.vertex, lg.value, lg.count, w);
}
}  // namespace detail

template <class M>
class ElementTermOf final : public Term {
 public:
  ElementTermOf(Property p, LawKind k, M measure, Law law, std::vector<double> weight)
      : prop_(p), kind_(k), measure_(std::move(measure)), law_(std::move(law)), weight_(std::move(weight)) {}
  Property property() const override { return prop_; }
  LawKind law() const override { return kind_; }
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
    std::visit([&](const auto& law) { blocks(law, g, out); }, law_);
  }

  LimitUsage limit_usage(const Geometry& g) const override {
    LimitUsage u;
    const double lo = detail::law_lower(law_), hi = detail::law_upper(law_);
    for (int e = 0; e < measure_.count(); ++e) {
      const double f = detail::usage(measure_.delta(g, e), lo, hi);
      if (f > u.fraction) u = {f, e};
    }
    return u;
  }

 private:
  // One law dispatch for all elements, as in run(): inlined, the law's value U, which no block
  // needs, is not computed. Each of the receiver's parts takes its own range of elements.
  template <class L>
  void blocks(const L& law, const Geometry& g, BlockSink& sink) const {
    const int n = measure_.count(), parts = sink.parts();
    parallel::for_each(parts, parts > 1 && g.parallel(), [&](int p) {
      blocks(law, g, static_cast<int>(static_cast<long>(n) * p / parts),
             static_cast<int>(static_cast<long>(n) * (p + 1) / parts), sink.part(p));
    });
  }
  template <class L>
  void blocks(const L& law, const Geometry& g, int begin, int end, BlockSink& out) const {
    for (int e = begin; e < end; ++e) {
      const LawValue v = law(measure_.delta(g, e));
      // A measure that states its own curvature (springs) adds U′∇²δ where that is positive
      // semi-definite (U′ > 0): under tension it is what holds the surface transversally.
      if constexpr (requires(const M& m) { m.add_curvature(g, e, 0.0, out); })
        if (const double c = weight(e) * v.du; c > 0) measure_.add_curvature(g, e, c, out);
      const double w = weight(e) * std::max(0.0, v.d2u);
      if (w == 0) continue;
      LocalGradient lg;
      LocalGradientSink sink{g, lg};
      measure_.chain(g, e, 1.0, sink);
      detail::add_outer(lg, w, out);
    }
  }

  // Each element writes only its own adjoint entries, so the loop may run in parallel; an
  // element past a limit makes the sum +inf, and the first such element is then named.
  //
  // The elements go through in batches of kBatch, one stage at a time: δ, the law (the barrier
  // law for the whole batch in SIMD lanes, BarrierLaw::values), then the chain rule and the sum.
  // When every energy of the batch is finite, as it nearly always is, the chain and the sum are
  // loops without a branch per element (one per element, which kept the compiler from
  // interleaving elements, cost ~10 % of an evaluation; one loop of each kind for both cases, the
  // test hoisted, still 2–4 %). Every element's arithmetic, and the order of the sum, are those
  // of one element at a time.
  template <class L>
  double run(const L& law, const Geometry& g, Adjoint* adj, Violation* violation) const {
    std::atomic<bool> continued{false};  // rare, so a relaxed store where it happens
    const double energy = parallel::sum_ranges(measure_.count(), g.parallel(), [&](int begin, int end) {
      double s = 0, d[kBatch], u[kBatch], du[kBatch];
      for (int first = begin; first < end; first += kBatch) {
        const int m = std::min(kBatch, end - first);
        for (int i = 0; i < m; ++i) d[i] = measure_.delta(g, first + i);
        if (detail::values(law, d, m, u, du)) continued.store(true, std::memory_order_relaxed);
        bool finite = true;  // almost always: then the chain and the sum run without a branch
        for (int i = 0; i < m; ++i) finite &= std::isfinite(u[i]);
        if (finite) {
          if (adj) {
            AdjointSink sink{*adj};
            for (int i = 0; i < m; ++i) measure_.chain(g, first + i, weight(first + i) * du[i], sink);
          }
          for (int i = 0; i < m; ++i) s += weight(first + i) * u[i];
          continue;
        }
        for (int i = 0; i < m; ++i) {
          if (!std::isfinite(u[i])) {
            s += kInf;
            continue;
          }
          if (adj) {
            AdjointSink sink{*adj};
            measure_.chain(g, first + i, weight(first + i) * du[i], sink);
          }
          s += weight(first + i) * u[i];
        }
      }
      return s;
    });
    if (violation && continued.load(std::memory_order_relaxed)) violation->continued = true;
    if (std::isfinite(energy)) return energy;
    for (int e = 0; e < measure_.count(); ++e)
      if (const double d = measure_.delta(g, e); !std::isfinite(law(d).u)) {
        if (violation) *violation = {name(), e, d, law.lower(), law.upper()};
        break;
      }
    return kInf;
  }

  static constexpr int kBatch = 128;
  double weight(int e) const { return weight_.empty() ? 1.0 : weight_[e]; }

  Property prop_;
  LawKind kind_;
  M measure_;
  Law law_;
  std::vector<double> weight_;  // empty: all 1
};

/// A global measure struct of measures.h (value, chain) behind the GlobalMeasure interface.
template <class M>
class GlobalMeasureOf final : public GlobalMeasure {
 public:
  GlobalMeasureOf(Property p, M m) : prop_(p), m_(std::move(m)) {}
  Property property() const override { return prop_; }
  unsigned needs() const override { return M::needs; }
  double value(const Geometry& g) const override { return m_.value(g); }
  void gradient(const Geometry& g, std::span<double> out) const override {
    Adjoint adj;
    adj.reset(g.mesh(), M::needs);
    AdjointSink sink{adj};
    m_.chain(g, 1.0, sink);
    std::fill(out.begin(), out.end(), 0.0);
    g.backprop(adj, out);
  }
  const M& get() const { return m_; }

 private:
  Property prop_;
  M m_;
};

template <class M>
class GlobalTermOf final : public GlobalTerm {
 public:
  GlobalTermOf(Property p, LawKind k, M measure, Law law, double target, double norm)
      : kind_(k), measure_(p, std::move(measure)), law_(std::move(law)), target_(target), norm_(norm) {}
  Property property() const override { return measure_.property(); }
  LawKind law() const override { return kind_; }
  unsigned needs() const override { return M::needs; }
  const GlobalMeasure& measure() const override { return measure_; }

  double evaluate(const Geometry& g, Adjoint* adj, Violation* violation) const override {
    const double d = delta(g);
    const LawValue v = energy::evaluate(law_, d);
    if (violation && std::visit([d](const auto& l) { return detail::on_continuation(l, d); }, law_))
      violation->continued = true;
    if (!std::isfinite(v.u)) {
      if (violation) *violation = {name(), -1, d, detail::law_lower(law_), detail::law_upper(law_)};
      return kInf;
    }
    if (adj) {
      AdjointSink sink{*adj};
      measure_.get().chain(g, v.du / norm_, sink);
    }
    return v.u;
  }

  LimitUsage limit_usage(const Geometry& g) const override {
    return {detail::usage(delta(g), detail::law_lower(law_), detail::law_upper(law_)), -1};
  }

  void vertex_energies(const Geometry& g, std::vector<double>& pv) const override {
    const double u = energy::evaluate(law_, delta(g)).u, A = g.total_area();
    for (int t = 0; t < g.mesh().num_faces(); ++t)
      for (int v : g.mesh().faces()[t]) pv[v] += u * g.area(t) / (3 * A);
  }

  double rank_one(const Geometry& g, std::span<double> u) const override {
    measure_.gradient(g, u);
    for (double& v : u) v /= norm_;
    return std::max(0.0, energy::evaluate(law_, delta(g)).d2u);
  }

  // The smoothed |θ| of the DIAD measure adds U′·D0 l_j |θ_j|″_ϵ ∇θ_j∇θ_jᵀ per edge to ∇²U: large
  // (∝ 1/ϵ) near θ = 0 and positive where ΔA′ > ΔA0′. Its positive part goes into the blocks.
  void gauss_newton(const Geometry& g, BlockSink& out) const override {
    if constexpr (requires(const M& m) { m.eps; }) {
      const M& m = measure_.get();
      if (m.width() <= 0) return;
      const double c = energy::evaluate(law_, delta(g)).du / norm_;
      if (c <= 0) return;
      for (int j = 0; j < g.mesh().num_edges(); ++j) {
        const double w = c * m.D0 * g.length(j) * m.curvature(g.angle(j));
        if (w < 1e-12) continue;
        LocalGradient lg;
        LocalGradientSink sink{g, lg};
        sink.angle(j, 1.0);
        detail::add_outer(lg, w, out);
      }
    }
  }

  LawValue law_of_measure(double q) const override {
    const LawValue v = energy::evaluate(law_, (q - target_) / norm_);
    return {v.u, v.du / norm_, v.d2u / (norm_ * norm_)};
  }
  double kink_width() const override {
    if constexpr (requires(const M& m) { m.eps; }) return measure_.get().width();
    return -1;
  }

 private:
  double delta(const Geometry& g) const { return (measure_.value(g) - target_) / norm_; }
  LawKind kind_;
  GlobalMeasureOf<M> measure_;
  Law law_;
  double target_, norm_;
};

}  // namespace rbc::energy

#pragma once
// Laws: the scalar energy U(δ) of one element (or one global property) as a function of its
// dimensionless variation δ. A term is a measure (δ per element) combined with a law.
//
// Every law gives U, U′ and U″ (U″ is the Gauss–Newton weight). Laws with limits (barrier,
// WLC–POW) come in two forms:
//  * pure:      U = +inf outside the limits (the model as written);
//  * continued: beyond a fraction c (default 0.98) of each limit, U is replaced by its C²
//               second-order Taylor polynomial at that point, so a line search never sees inf
//              . Inside c·limits both forms are identical.
#include <variant>

#include "energy/barrier_integral.h"

namespace rbc::energy {

/// The laws a term may have (each defined below, and one alternative of `Law`); Off: the term is
/// not built and costs nothing.
enum class LawKind { Off, Quadratic, Barrier, WlcPow, Linear };

/// Value and first two derivatives of a law at one δ.
struct LawValue {
  double u = 0, du = 0, d2u = 0;
};

/// C² quadratic extension of a law beyond c·δL and c·δU.
class Continuation {
 public:
  Continuation() = default;  // disabled: never extends
  template <class Pure>
  Continuation(const Pure& pure, double lower, double upper, double fraction)
      : enabled_(true), lo_(fraction * lower), hi_(fraction * upper), at_lo_(pure(lo_)), at_hi_(pure(hi_)) {}

  bool enabled() const { return enabled_; }
  double lower_switch() const { return lo_; }
  double upper_switch() const { return hi_; }
  /// Whether δ lies in an extended region (beyond a switch point). Without branches, so that a
  /// loop of these tests runs in SIMD lanes (BarrierLaw::values).
  bool extends(double d) const { return enabled_ & (!(d >= lo_) | !(d <= hi_)); }
  /// True if δ lies in an extended region; then `out` holds the Taylor polynomial there.
  bool extend(double d, LawValue& out) const {
    if (!extends(d)) return false;
    const LawValue& a = d > hi_ ? at_hi_ : at_lo_;
    const double h = d - (d > hi_ ? hi_ : lo_);
    out = {a.u + h * (a.du + 0.5 * h * a.d2u), a.du + h * a.d2u, a.d2u};
    return true;
  }

 private:
  bool enabled_ = false;
  double lo_ = 0, hi_ = 0;
  LawValue at_lo_, at_hi_;
};

/// U = (K/2) δ². No limits.
struct QuadraticLaw {
  double K;
  LawValue operator()(double d) const { return {0.5 * K * d * d, K * d, K}; }
  double lower() const { return -kInf; }
  double upper() const { return kInf; }
};

/// U = c δ: the potential of a constant generalised force −c (external loads). No limits, no curvature.
struct LinearLaw {
  double c;
  LawValue operator()(double d) const { return {c * d, c, 0}; }
  double lower() const { return -kInf; }
  double upper() const { return kInf; }
};

/// Tan's barrier law: U = k̂ Φ_n(δ), U′ = F̂(δ) = k̂ δ (1 + g)^n (Eqs. 17, 19).
class BarrierLaw {
 public:
  BarrierLaw(double khat, double lower, double upper, int n, bool continued, double fraction = 0.98);
  // Always inlined, so that a caller using only U′ and U″ (the Gauss–Newton blocks) drops U.
  [[gnu::always_inline]] LawValue operator()(double d) const {
    LawValue v;
    if (cont_.extend(d, v)) return v;
    return pure(d);
  }
  [[gnu::always_inline]] LawValue pure(double d) const {
    return {khat_ * phi_.phi(d), khat_ * phi_.force(d), khat_ * phi_.stiffness(d)};
  }
  /// U and U′ at m values at once (the term loops' batches), bit for bit those of operator(),
  /// and whether any δ lay on the continuation: the pure law in SIMD lanes, then the continuation
  /// where it applies.
  bool values(const double* d, int m, double* u, double* du) const;
  double lower() const { return phi_.lower(); }
  double upper() const { return phi_.upper(); }
  double khat() const { return khat_; }
  const Continuation& continuation() const { return cont_; }

 private:
  double khat_;
  BarrierIntegral phi_;
  Continuation cont_;
};

/// Worm-like-chain spring with power-law repulsion (docs/model.md §4.1, Eqs. 6–7), per unit reference
/// length: the energy of spring j is l0_j · w(δ), δ = l/l0_j − 1, s = x0 (1 + δ):
///   w(δ) = (kBT/p) [ (3s² − 2s³)/(4 x0 (1 − s)) + c P_q(δ) ] − w(0),
///   c = 1/(4(1−x0)²) − 1/4 + x0 (force balance at l0), P_1 = −ln(1+δ), P_q = (1+δ)^(1−q)/(q−1).
/// kBT/p is fixed by Eq. 7 from the shear modulus ks at the representative length l0.
class WlcPowLaw {
 public:
  WlcPowLaw(double ks, double l0, double x0, int q, bool continued, double fraction = 0.98);
  LawValue operator()(double d) const {
    LawValue v;
    if (cont_.extend(d, v)) return v;
    return pure(d);
  }
  LawValue pure(double d) const;
  double lower() const { return -1.0; }
  double upper() const { return 1.0 / x0_ - 1.0; }
  double kbt_over_p() const { return kbt_p_; }
  const Continuation& continuation() const { return cont_; }

 private:
  LawValue raw(double d) const;
  double x0_;
  int q_;
  double kbt_p_, c_, w0_ = 0;
  Continuation cont_;
};

using Law = std::variant<QuadraticLaw, BarrierLaw, WlcPowLaw, LinearLaw>;

/// Value of any law (one dispatch; terms dispatch once per evaluation, not per element).
inline LawValue evaluate(const Law& law, double d) {
  return std::visit([d](const auto& l) { return l(d); }, law);
}

}  // namespace rbc::energy

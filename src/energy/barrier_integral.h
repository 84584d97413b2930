#pragma once
// The nonlinear force law of Tan's model (docs/model.md §5.1, Eq. 17) in units of k̂:
//   f(δ) = δ [1 + g(δ)]^n,   g(δ) = 1 / ((δ − δL)(δU − δ)),   δL < 0 < δU,
// and its energy integral Φ_n(δ) = ∫_0^δ f(ψ) dψ (Eq. 19), so that Û = k̂ Φ_n.
//
// Φ_n is evaluated two ways, each where it is accurate:
//  * for |δ| ≤ R = 0.25·min(−δL, δU), where the closed form cancels badly, as δ² ψ(δ) with ψ one
//    polynomial in t = δ/R: the 64-term power series about 0 (long double), economised through its
//    Chebyshev expansion on [−1, 1] down to the degree where the dropped tail is below 1e-17 of ψ
//    (16–21 for n = 1–4: the nearest pole of ψ is at 4R, so the Chebyshev coefficients fall ~8×
//    per degree). It replaced a 32-piece table of degree-8 pieces: twice the multiply-adds, but
//    with the same coefficients for every element, so a batch of elements (phi_force, the term
//    loops) runs in SIMD lanes with no per-element gather (1.5 against ~6.8 ns per element);
//  * the closed form of docs/model.md §5.3 for any integer n ≥ 1, with every
//    ∫p^(−i) written through log1p/expm1 so that no single piece cancels.
// docs/model.md §5.3 suggests Gauss–Legendre for small δ; the polynomial is as accurate and
// several times cheaper per element (no pow, no log), which matters because it runs ~20 000
// times per energy evaluation.
#include <cmath>
#include <limits>
#include <vector>

namespace rbc::energy {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

class BarrierIntegral {
 public:
  /// lower < 0 < upper, n ≥ 1. Throws std::invalid_argument otherwise.
  BarrierIntegral(double lower, double upper, int n);

  double lower() const { return lo_; }
  double upper() const { return hi_; }
  int n() const { return n_; }

  /// Φ_n(δ); +inf when δ is not strictly inside (δL, δU). Inline, as the polynomial it evaluates.
  double phi(double d) const {
    if (!(d > lo_ && d < hi_)) return kInf;
    return std::abs(d) <= series_radius_ ? phi_polynomial(d) : phi_closed(d);
  }
  /// f(δ) = dΦ/dδ; +inf / −inf outside the limits.
  double force(double d) const {
    if (!(d > lo_ && d < hi_)) return d > 0 ? kInf : -kInf;
    const double base = 1.0 + 1.0 / ((d - lo_) * (hi_ - d));
    double b = 1.0;
    for (int i = 0; i < n_; ++i) b *= base;
    return d * b;
  }
  /// f′(δ) = d²Φ/dδ²; +inf outside the limits. Inline (as force), so that callers that use only
  /// U and U′ do not pay for it.
  double stiffness(double d) const {
    if (!(d > lo_ && d < hi_)) return kInf;
    const double p = d - lo_, q = hi_ - d;
    const double g = 1.0 / (p * q);
    const double base = 1.0 + g;
    double b1 = 1.0;  // base^(n-1)
    for (int i = 1; i < n_; ++i) b1 *= base;
    const double dg = (p - q) * g * g;
    return b1 * base + n_ * d * b1 * dg;
  }
  /// Nonlinearity ratio r = 1 + 1/((−δL)δU): the linear modulus is K = k̂ r^n (Eq. 20).
  double ratio() const { return 1.0 + 1.0 / (-lo_ * hi_); }

  /// Φ_n and f at m values at once, the same numbers bit for bit as phi() and force(): the
  /// polynomial and the force for every element, stage by stage across the batch (each stage a
  /// loop the compiler runs in SIMD lanes), then the rare element beyond R, or outside the limits,
  /// one at a time.
  void phi_force(const double* d, int m, double* phi, double* force) const;

  /// The evaluation paths, exposed so tests can check each where the other is valid: the
  /// polynomial phi() uses inside the series radius, the series it was made from, and the closed
  /// form.
  double phi_polynomial(double d) const {
    const double t = d * inv_radius_;
    int k = degree();
    double psi = poly_[k];
    for (--k; k >= 0; --k) psi = psi * t + poly_[k];
    return d * d * psi;
  }
  /// The degree of the polynomial in t = δ/R.
  int degree() const { return static_cast<int>(poly_.size()) - 1; }
  double phi_series(double d) const;
  // Pure (no side effects): a caller that drops U, such as the Gauss–Newton blocks, drops the call.
  [[gnu::pure]] double phi_closed(double d) const;
  /// The radius within which phi() uses the polynomial.
  double series_radius() const { return series_radius_; }

 private:
  double lo_, hi_;
  int n_;
  double series_radius_;         // 0.25·min(−δL, δU)
  std::vector<double> series_;   // Φ = δ² Σ_k series_[k] δ^k
  double inv_radius_;            // 1/series_radius_: δ ↦ t
  std::vector<double> poly_;     // ψ = Σ_j poly_[j] t^j, t = δ/R ∈ [−1, 1]
  std::vector<double> cp_, cq_;  // closed form: Σ_i cp_[i] ∫p^-i + Σ_j cq_[j] ∫q^-j, i,j = 1..n
  std::vector<double> wp_, wq_;  // cp_[i] (−δL)^(1−i)/(1−i), cq_[i] δU^(1−i)/(1−i), i ≥ 2
};

}  // namespace rbc::energy

#pragma once
// Independent reference for the barrier energy: adaptive Gauss–Legendre quadrature of the
// force law in long double. Used only by tests, never by the library.
#include <cmath>
#include <vector>

namespace rbc::test {

struct GaussLegendre {
  std::vector<long double> x, w;
  explicit GaussLegendre(int n) : x(n), w(n) {
    for (int i = 0; i < n; ++i) {
      long double z = std::cos(3.14159265358979323846L * (i + 0.75L) / (n + 0.5L)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        long double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-21L) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
  template <class F>
  long double integrate(F&& f, long double a, long double b) const {
    long double m = (a + b) / 2, h = (b - a) / 2, s = 0;
    for (size_t i = 0; i < x.size(); ++i) s += w[i] * f(m + h * x[i]);
    return s * h;
  }
};

/// ∫_a^b f by recursive bisection until a 12- and a 24-point rule agree to rtol.
template <class F>
long double adaptive_integral(F&& f, long double a, long double b, long double rtol = 1e-18L, int depth = 0) {
  static const GaussLegendre g12(12), g24(24);
  const long double i12 = g12.integrate(f, a, b), i24 = g24.integrate(f, a, b);
  if (depth > 60 || std::fabs(i24 - i12) <= rtol * std::fabs(i24)) return i24;
  const long double m = (a + b) / 2;
  return adaptive_integral(f, a, m, rtol, depth + 1) + adaptive_integral(f, m, b, rtol, depth + 1);
}

/// Φ_n(δ) = ∫_0^δ ψ [1 + 1/((ψ−L)(U−ψ))]^n dψ in long double.
inline long double barrier_phi_reference(long double d, long double L, long double U, int n) {
  auto f = [&](long double s) {
    long double b = 1 + 1 / ((s - L) * (U - s)), r = 1;
    for (int i = 0; i < n; ++i) r *= b;
    return s * r;
  };
  return adaptive_integral(f, 0.0L, d);
}

}  // namespace rbc::test

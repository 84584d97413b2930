#include "energy/barrier_integral.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rbc::energy {
namespace {

constexpr int kMaxSeriesTerms = 64;

long double binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0L;
  long double c = 1.0L;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// Adds coef / (p^a q^b) as partial fractions in 1/p^i and 1/q^j, using p + q = W.
void add_partial_fractions(int a, int b, long double coef, long double W, std::vector<long double>& cp,
                           std::vector<long double>& cq) {
  if (a == 0) {
    cq[b] += coef;
    return;
  }
  if (b == 0) {
    cp[a] += coef;
    return;
  }
  for (int i = 1; i <= a; ++i) cp[i] += coef * binomial(a + b - i - 1, b - 1) / std::pow(W, a + b - i);
  for (int j = 1; j <= b; ++j) cq[j] += coef * binomial(a + b - j - 1, a - 1) / std::pow(W, a + b - j);
}

// ψ(Rt) = Σ_k psi[k] R^k t^k on t ∈ [−1, 1], as the monomials of its Chebyshev expansion cut where
// the dropped tail is below 1e-17 of the constant coefficient (a degree ~10 lower than cutting the
// power series itself at that accuracy: its terms fall only 4× per degree). In long double, from
// the 64 terms of the series (at |t| = 1 its k-th term is ~k^(n−1) 4^(−k) of ψ: ~1e-23 at k = 64
// for n = 10).
std::vector<double> economised(const std::vector<long double>& psi, long double R) {
  const int K = static_cast<int>(psi.size());
  // power holds t^k in the Chebyshev basis; t·T_0 = T_1 and t·T_j = (T_(j+1) + T_(j−1))/2.
  std::vector<long double> cheb(K, 0.0L), power(K + 1, 0.0L), next(K + 1);
  power[0] = 1.0L;
  long double Rk = 1.0L;
  for (int k = 0; k < K; ++k, Rk *= R) {
    for (int j = 0; j <= k; ++j) cheb[j] += psi[k] * Rk * power[j];
    std::fill(next.begin(), next.end(), 0.0L);
    next[1] += power[0];
    for (int j = 1; j <= k; ++j) next[j + 1] += power[j] / 2, next[j - 1] += power[j] / 2;
    power.swap(next);
  }
  int degree = K - 1;
  for (long double tail = 0; degree > 0 && tail + std::abs(cheb[degree]) < 1e-17L * std::abs(cheb[0]); --degree)
    tail += std::abs(cheb[degree]);
  // Back to monomials: T_0 = 1, T_1 = t, T_(j+1) = 2t T_j − T_(j−1).
  std::vector<long double> mono(degree + 1, 0.0L), prev(degree + 2, 0.0L), cur(degree + 2, 0.0L), nxt(degree + 2);
  prev[0] = 1.0L, cur[1] = 1.0L;
  mono[0] = cheb[0];
  for (int j = 1; j <= degree; ++j) {
    for (int i = 0; i <= j; ++i) mono[i] += cheb[j] * cur[i];
    std::fill(nxt.begin(), nxt.end(), 0.0L);
    for (int i = 0; i <= j; ++i) nxt[i + 1] += 2 * cur[i];
    for (int i = 0; i <= j; ++i) nxt[i] -= prev[i];
    prev.swap(cur), cur.swap(nxt);
  }
  return {mono.begin(), mono.end()};
}

}  // namespace

BarrierIntegral::BarrierIntegral(double lower, double upper, int n) : lo_(lower), hi_(upper), n_(n) {
  if (!(lower < 0.0) || !(upper > 0.0) || !std::isfinite(lower) || !std::isfinite(upper))
    throw std::invalid_argument("barrier law needs limits lower < 0 < upper, got (" + std::to_string(lower) + ", " +
                                std::to_string(upper) + ")");
  if (n < 1) throw std::invalid_argument("barrier law power n must be >= 1, got " + std::to_string(n));

  // Closed form: Φ = δ²/2 + Σ_k C(n,k) J_k, with ψ/(pq)^k = [U/(p^(k-1) q^k) + L/(p^k q^(k-1))]/W.
  const long double L = lo_, U = hi_, W = U - L;
  std::vector<long double> cp(n + 1, 0.0L), cq(n + 1, 0.0L);
  for (int k = 1; k <= n; ++k) {
    const long double w = binomial(n, k) / W;
    add_partial_fractions(k - 1, k, w * U, W, cp, cq);
    add_partial_fractions(k, k - 1, w * L, W, cp, cq);
  }
  cp_.assign(cp.begin(), cp.end());
  cq_.assign(cq.begin(), cq.end());
  wp_.assign(n + 1, 0.0);
  wq_.assign(n + 1, 0.0);
  for (int i = 2; i <= n; ++i) {
    wp_[i] = static_cast<double>(cp[i] * std::pow(-L, 1.0L - i) / (1.0L - i));
    wq_[i] = static_cast<double>(cq[i] * std::pow(U, 1.0L - i) / (1.0L - i));
  }

  // Series: g = 1/(c0 + c1 ψ − ψ²) with c0 = −LU, c1 = L + U; then (1 + g)^n; Φ = Σ H_k δ^(k+2)/(k+2).
  const long double c0 = -L * U, c1 = L + U;
  std::vector<long double> g(kMaxSeriesTerms, 0.0L);
  g[0] = 1.0L / c0;
  g[1] = -c1 * g[0] / c0;
  for (int k = 2; k < kMaxSeriesTerms; ++k) g[k] = (g[k - 2] - c1 * g[k - 1]) / c0;
  std::vector<long double> h = g, H(kMaxSeriesTerms, 0.0L);
  h[0] += 1.0L;
  H[0] = 1.0L;
  for (int m = 0; m < n; ++m) {
    std::vector<long double> next(kMaxSeriesTerms, 0.0L);
    for (int i = 0; i < kMaxSeriesTerms; ++i)
      for (int j = 0; i + j < kMaxSeriesTerms; ++j) next[i + j] += H[i] * h[j];
    H.swap(next);
  }
  series_.resize(kMaxSeriesTerms);
  std::vector<long double> psi(kMaxSeriesTerms);  // ψ = Φ/δ² = Σ_k psi[k] δ^k
  for (int k = 0; k < kMaxSeriesTerms; ++k) psi[k] = H[k] / (k + 2), series_[k] = static_cast<double>(psi[k]);
  series_radius_ = 0.25 * std::min(-lo_, hi_);
  inv_radius_ = 1 / series_radius_;
  poly_ = economised(psi, series_radius_);
}

double BarrierIntegral::phi_series(double d) const {
  // Every term: the series in double is the reference the table is tested against (it is made
  // from the same series in long double), not the hot path. Even and odd coefficients as two
  // Horner chains in δ².
  const double d2 = d * d;
  double even = 0.0, odd = 0.0;
  int k = kMaxSeriesTerms - 1;
  if (k % 2 == 0) even = series_[k--];
  for (; k > 0; k -= 2) {
    odd = odd * d2 + series_[k];
    even = even * d2 + series_[k - 1];
  }
  return (even + d * odd) * d2;
}

double BarrierIntegral::phi_closed(double d) const {
  if (!(d > lo_ && d < hi_)) return kInf;
  // p/p0 = 1 + x and q/q0 = 1 + y. For i ≥ 2 the pieces (p/p0)^(1−i) − 1 are written as
  // (r − 1)(1 + r + … + r^(i−2)), r = p0/p, with r − 1 = −x r: rational and free of cancellation,
  // so no pow or expm1 per element (they were a third of an evaluation's time).
  const double x = d / -lo_, y = -d / hi_;
  double s = 0.5 * d * d + cp_[1] * std::log1p(x) - cq_[1] * std::log1p(y);
  const double rp = 1.0 / (1.0 + x), rq = 1.0 / (1.0 + y), dp = -x * rp, dq = -y * rq;
  double sum_p = 1.0, sum_q = 1.0, pow_p = 1.0, pow_q = 1.0;
  for (int i = 2; i <= n_; ++i) {
    s += wp_[i] * dp * sum_p - wq_[i] * dq * sum_q;
    pow_p *= rp, pow_q *= rq;
    sum_p += pow_p, sum_q += pow_q;
  }
  return s;
}

void BarrierIntegral::phi_force(const double* d, int m, double* __restrict phi, double* __restrict force) const {
  // In stages of at most kStage elements, whose t (then 1 + g) stays in the first level of cache.
  constexpr int kStage = 128;
  const double* c = poly_.data();
  const int k_max = degree();
  for (int first = 0; first < m; first += kStage) {
    const int s = std::min(kStage, m - first);
    const double* __restrict x = d + first;
    double* __restrict u = phi + first;
    double* __restrict f = force + first;
    // Elements beyond R are redone one at a time below; in the lanes they stand in as δ = 0, so
    // that no lane divides by zero at a limit or overflows far past one (the sanitized tests trap
    // both).
    double y[kStage], t[kStage];
    int beyond = 0;  // an int and no branch, so that this loop too runs in lanes
    for (int i = 0; i < s; ++i) {
      const int outside = !(std::abs(x[i]) <= series_radius_);
      y[i] = outside ? 0.0 : x[i];
      beyond |= outside;
    }
    // Horner with the degree outermost: every element's chain advances one step per pass, so the
    // passes have no dependence within them and fill the lanes.
    for (int i = 0; i < s; ++i) t[i] = y[i] * inv_radius_, u[i] = c[k_max];
    for (int k = k_max - 1; k >= 0; --k)
      for (int i = 0; i < s; ++i) u[i] = u[i] * t[i] + c[k];
    for (int i = 0; i < s; ++i) u[i] = y[i] * y[i] * u[i];
    for (int i = 0; i < s; ++i) t[i] = 1.0 + 1.0 / ((y[i] - lo_) * (hi_ - y[i])), f[i] = t[i];
    for (int k = 1; k < n_; ++k)
      for (int i = 0; i < s; ++i) f[i] *= t[i];
    for (int i = 0; i < s; ++i) f[i] *= y[i];
    if (beyond)
      for (int i = 0; i < s; ++i)
        if (!(std::abs(x[i]) <= series_radius_)) u[i] = this->phi(x[i]), f[i] = this->force(x[i]);
  }
}

}  // namespace rbc::energy

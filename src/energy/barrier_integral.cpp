#include "energy/barrier_integral.h"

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
  // Piece p covers [−R + 2hp, −R + 2h(p + 1)], half-width h = R/kPieces; about its centre c,
  // ψ(c + h t) = Σ_j a_j t^j with a_j = h^j Σ_k psi[k] C(k, j) c^(k−j).
  const long double R = series_radius_, half = R / kPieces;
  piece_scale_ = static_cast<double>(kPieces / (2 * R));
  table_.assign(kPieces * kCoefficients, 0.0);
  for (int p = 0; p < kPieces; ++p) {
    const long double c = -R + half * (2 * p + 1);
    for (int j = 0; j < kCoefficients; ++j) {
      long double a = 0;
      for (int k = kMaxSeriesTerms - 1; k >= j; --k) a = a * c + psi[k] * binomial(k, j);
      // The Horner sum above is Σ_k psi[k] C(k, j) c^(k − j) (its powers of c count from j).
      table_[p * kCoefficients + j] = static_cast<double>(a * std::pow(half, static_cast<long double>(j)));
    }
  }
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

}  // namespace rbc::energy

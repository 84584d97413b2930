#include "energy/law.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rbc::energy {

BarrierLaw::BarrierLaw(double khat, double lower, double upper, int n, bool continued, double fraction)
    : khat_(khat), phi_(lower, upper, n) {
  if (continued) cont_ = Continuation([this](double d) { return pure(d); }, lower, upper, fraction);
}

bool BarrierLaw::values(const double* d, int m, double* u, double* du) const {
  phi_.phi_force(d, m, u, du);
  for (int i = 0; i < m; ++i) u[i] *= khat_, du[i] *= khat_;
  int extended = 0;  // an int OR, so that the test runs in lanes
  for (int i = 0; i < m; ++i) extended |= cont_.extends(d[i]);
  if (extended)
    for (int i = 0; i < m; ++i)
      if (LawValue v; cont_.extend(d[i], v)) u[i] = v.u, du[i] = v.du;
  return extended != 0;
}

WlcPowLaw::WlcPowLaw(double ks, double l0, double x0, int q, bool continued, double fraction) : x0_(x0), q_(q) {
  if (!(x0 > 0 && x0 < 1))
    throw std::invalid_argument("WLC x0 = l0/lmax must lie in (0, 1), got " + std::to_string(x0));
  if (q < 1) throw std::invalid_argument("POW exponent q must be >= 1, got " + std::to_string(q));
  const double om = 1.0 - x0;
  c_ = 1.0 / (4 * om * om) - 0.25 + x0;
  const double B = x0 / (2 * om * om * om) - 1.0 / (4 * om * om) + 0.25;
  kbt_p_ = ks / (std::sqrt(3.0) / (4 * l0) * (B + (q + 1) * c_));  // Eq. 7 solved for kBT/p
  w0_ = raw(0.0).u;
  if (continued) cont_ = Continuation([this](double d) { return pure(d); }, lower(), upper(), fraction);
}

LawValue WlcPowLaw::raw(double d) const {
  const double s = x0_ * (1 + d), om = 1 - s, r = 1 + d;
  // Tested on 1 − s and 1 + δ themselves: at δ = upper() the rounded 1 − s can be 0 (found by
  // the FP-trapping sanitized tests as a division by zero).
  if (!(r > 0 && om > 0)) return {kInf, d > 0 ? kInf : -kInf, kInf};
  double pow_q = 1.0 / r;  // (1+δ)^(−q) by repeated products: std::pow was a third of the spring's cost
  for (int i = 1; i < q_; ++i) pow_q /= r;
  const double pow_energy = q_ == 1 ? -std::log(r) : r * pow_q / (q_ - 1);
  return {kbt_p_ * ((3 * s * s - 2 * s * s * s) / (4 * x0_ * om) + c_ * pow_energy),
          kbt_p_ * (1 / (4 * om * om) - 0.25 + s - c_ * pow_q),
          kbt_p_ * (x0_ / (2 * om * om * om) + x0_ + q_ * c_ * pow_q / r)};
}

LawValue WlcPowLaw::pure(double d) const {
  LawValue v = raw(d);
  v.u -= w0_;
  return v;
}

}  // namespace rbc::energy

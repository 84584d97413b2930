#pragma once
// The dihedral angle of a hinge from its sine and cosine, θ = atan2(s, c) with s² + c² = 1, without
// atan2: θ = 2 atan(t), t = s/(1 + c) ∈ [−1, 1] when c ≥ 0 (|θ| ≤ π/2, every hinge of a membrane
// but the sharpest), and atan(|t|) from a table of 64 pieces over [0, 1], each the degree-8 Taylor
// expansion of atan about its centre (made once in long double from the recurrence of 1/(1 + t²);
// the nearest singularity, ±i, is at least 128 half-widths away, so the tail is below 1e-20), with
// the sign of t put back so that θ is exactly odd; the first piece (|θ| < 1/32 rad) by atan's own
// series, so that small angles keep their relative accuracy. Sharper hinges fall back to
// std::atan2. atan2 was 11 % of a nonlinear evaluation.
#include <algorithm>
#include <array>
#include <cmath>

namespace rbc::geometry {

class AtanTable {
 public:
  static constexpr int kPieces = 64, kCoefficients = 9;
  AtanTable();
  /// atan(t) for t ∈ [−1, 1].
  double operator()(double t) const {
    const double u = std::abs(t) * kPieces;
    if (u < 1) {                // the first piece by atan's own odd series, for relative accuracy at θ → 0
      const double t2 = t * t;  // t^10/11 < 1e-19 here
      return t * (1 + t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9)))));
    }
    const int p = std::min(static_cast<int>(u), kPieces - 1);
    const double x = 2 * (u - p) - 1, x2 = x * x, x4 = x2 * x2;  // across the piece, [−1, 1]
    const double* a = &coefficients_[p * kCoefficients];
    const double q0 = (a[0] + a[1] * x) + (a[2] + a[3] * x) * x2;
    const double q1 = (a[4] + a[5] * x) + (a[6] + a[7] * x) * x2;
    return std::copysign(q0 + (q1 + a[8] * x4) * x4, t);
  }

 private:
  std::array<double, kPieces * kCoefficients> coefficients_;
};

extern const AtanTable kAtan;

/// t = s/(1 + max(c, 0)), the argument of the table (used only where c ≥ 0; the max keeps it finite
/// at c = −1). Apart from hinge_angle, so that a batch of hinges divides in one stage, in SIMD lanes.
inline double hinge_quotient(double s, double c) {
  return s / (1 + std::max(c, 0.0));
}
/// atan2(s, c) for a unit (s, c), given t = hinge_quotient(s, c).
inline double hinge_angle(double s, double c, double t) {
  return c >= 0 ? 2 * kAtan(t) : std::atan2(s, c);
}
/// atan2(s, c) for a unit (s, c).
inline double hinge_angle(double s, double c) {
  return hinge_angle(s, c, hinge_quotient(s, c));
}

}  // namespace rbc::geometry

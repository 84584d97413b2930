#include "geometry/hinge_angle.h"

namespace rbc::geometry {

AtanTable::AtanTable() {
  const long double half = 0.5L / kPieces;
  for (int p = 0; p < kPieces; ++p) {
    const long double c = half * (2 * p + 1);
    // 1/(1 + (c + y)²) = 1/(A + B y + y²) = Σ b_k y^k: A b_k + B b_(k−1) + b_(k−2) = [k = 0].
    const long double A = 1 + c * c, B = 2 * c;
    long double b[kCoefficients];
    for (int k = 0; k < kCoefficients - 1; ++k)
      b[k] = ((k == 0) - (k >= 1 ? B * b[k - 1] : 0) - (k >= 2 ? b[k - 2] : 0)) / A;
    // atan(c + h x) = atan(c) + Σ_k b_k (h x)^(k+1)/(k + 1).
    coefficients_[p * kCoefficients] = static_cast<double>(std::atan(c));
    long double power = half;
    for (int k = 0; k < kCoefficients - 1; ++k, power *= half)
      coefficients_[p * kCoefficients + k + 1] = static_cast<double>(b[k] * power / (k + 1));
  }
}

const AtanTable kAtan;

}  // namespace rbc::geometry

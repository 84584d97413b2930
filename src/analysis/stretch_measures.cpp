#include "analysis/stretch_measures.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbc::analysis {
namespace {

double width(std::span<const double> x, const double* u) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t v = 0; 3 * v < x.size(); ++v) {
    const double p = x[3 * v] * u[0] + x[3 * v + 1] * u[1] + x[3 * v + 2] * u[2];
    lo = std::min(lo, p), hi = std::max(hi, p);
  }
  return hi - lo;
}

}  // namespace

StretchDiameters stretch_diameters(std::span<const double> x, const std::array<double, 3>& e) {
  // An orthonormal pair (a, b) spanning the plane ⊥ ê: a from the coordinate axis least aligned with ê.
  const int k = std::abs(e[0]) <= std::abs(e[1]) && std::abs(e[0]) <= std::abs(e[2]) ? 0
                : std::abs(e[1]) <= std::abs(e[2])                                   ? 1
                                                                                     : 2;
  double a[3] = {0, 0, 0};
  a[k] = 1;
  const double d = a[0] * e[0] + a[1] * e[1] + a[2] * e[2];
  for (int i = 0; i < 3; ++i) a[i] -= d * e[i];
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (double& c : a) c /= n;
  const double b[3] = {e[1] * a[2] - e[2] * a[1], e[2] * a[0] - e[0] * a[2], e[0] * a[1] - e[1] * a[0]};
  StretchDiameters out{width(x, e.data()), 0};
  constexpr int kDirections = 720;  // a width is π-periodic in the direction's angle
  for (int i = 0; i < kDirections; ++i) {
    const double phi = M_PI * i / kDirections, c = std::cos(phi), s = std::sin(phi);
    const double u[3] = {c * a[0] + s * b[0], c * a[1] + s * b[1], c * a[2] + s * b[2]};
    out.transverse = std::max(out.transverse, width(x, u));
  }
  return out;
}

}  // namespace rbc::analysis

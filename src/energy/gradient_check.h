#pragma once
// Finite-difference and Taylor checks of a term's analytic gradient, shared by the tests and by
// `rbcshape check-gradient`.
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "energy/model.h"

namespace rbc::energy {

struct GradientCheck {
  std::string term;
  double energy = 0;
  double directional = 0;   // g·d, largest over the directions tried
  double fd_rel_error = 0;  // max over directions of |FD − g·d| / |g·d| (5-point central difference)
  double fd_step = 0;
  std::vector<double> steps, remainders;  // Taylor: r(h) = |U(x+hd) − U(x) − h g·d|
  double taylor_slope = 0;                // log2 r(h)/r(h/2) over the halvings in the asymptotic range; ≈ 2
  // r(h) at round-off from the largest step on: U is linear along d (a load) and g·d exact there.
  bool linear = false;
  bool taylor_ok() const { return linear || std::abs(taylor_slope - 2) < 0.25; }
};

/// Checks term `term` (index into model.terms()) at x along `directions` random unit-∞-norm
/// directions. Steps scale with the mean edge length and stay below the distance to the
/// nearest |θ| kink (DIAD: within its smoothing width ϵ, or below every kink for ϵ = 0), so the
/// term is checked where it is smooth on the scale of the step.
GradientCheck check_gradient(Model& model, std::span<const double> x, int term, int directions = 3,
                             std::uint64_t seed = 12345);

}  // namespace rbc::energy

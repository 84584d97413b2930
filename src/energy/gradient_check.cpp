#include "energy/gradient_check.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace rbc::energy {

GradientCheck check_gradient(Model& model, std::span<const double> x0, int term, int directions, std::uint64_t seed) {
  const std::size_t n = x0.size();
  GradientCheck out;
  out.term = model.terms().at(term)->name();
  std::vector<double> g(n), x(n);
  const Evaluation e0 = model.evaluate(x0, g, term);
  out.energy = e0.total;
  if (!e0.feasible) {
    out.fd_rel_error = out.taylor_slope = NAN;
    return out;
  }

  // Step scale: the mean edge length (from a geometry of its own: the model's holds only what the
  // checked term needs, which for the volume is no length at all).
  geometry::Geometry full(model.mesh());
  full.update(x0, geometry::kAngles);
  double lbar = 0, min_height = INFINITY;
  for (int j = 0; j < model.mesh().num_edges(); ++j) lbar += full.length(j) / model.mesh().num_edges();
  for (int j = 0; j < model.mesh().num_edges(); ++j) {
    min_height = std::min(
        min_height,
        2 * std::min(full.area(model.mesh().edges()[j].fa), full.area(model.mesh().edges()[j].fb)) / full.length(j));
  }
  // A kinked term (DIAD) is smooth only on the scale of its kink width ϵ (exact |θ|: not at all at
  // θ = 0). So its directions are zeroed on the hinges with |θ| < θ_cut, and steps are bounded so
  // that no other θ moves by more than a quarter of max(θ_cut, ϵ): |dθ/dh| ≤ 4√3 / (min wing height)
  // for ‖d‖∞ = 1. The smoothed variant (ϵ > 0) is checked everywhere with its own, smaller θ_cut.
  const GlobalTerm* global = model.terms()[term]->global();
  const double width = global ? global->kink_width() : -1;
  const bool kinked = width >= 0;
  const double theta_cut = kinked ? std::max(5e-3, 5 * width) : 0;
  std::vector<char> masked(n, 0);
  if (kinked)
    for (int j = 0; j < model.mesh().num_edges(); ++j)
      if (std::abs(full.angle(j)) < theta_cut) {
        const mesh::Edge& E = model.mesh().edges()[j];
        for (int v : {E.v1, E.v2, E.w3, E.w4})
          for (int k = 0; k < 3; ++k) masked[3 * v + k] = 1;
      }
  const double step_bound = kinked ? 0.25 * std::max(theta_cut, width) * min_height / (4 * std::sqrt(3.0)) : INFINITY;
  const double h_fd = std::min(2e-4 * lbar, step_bound);  // 5-point truncation ~h⁴ stays below 1e-8
  out.fd_step = h_fd;

  auto energy_at = [&](const std::vector<double>& d, double h) {
    for (std::size_t i = 0; i < n; ++i) x[i] = x0[i] + h * d[i];
    return model.evaluate(x, {}, term).total;
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> d(n), best_d;
  for (int k = 0; k < directions; ++k) {
    for (std::size_t i = 0; i < n; ++i) d[i] = masked[i] ? 0.0 : u(rng);
    double gd = 0;
    for (std::size_t i = 0; i < n; ++i) gd += g[i] * d[i];
    const double fd =
        (-energy_at(d, 2 * h_fd) + 8 * energy_at(d, h_fd) - 8 * energy_at(d, -h_fd) + energy_at(d, -2 * h_fd)) /
        (12 * h_fd);
    const double rel = std::abs(fd - gd) / std::max(std::abs(gd), 1e-300);
    out.fd_rel_error = std::max(out.fd_rel_error, rel);
    if (std::abs(gd) >= std::abs(out.directional)) out.directional = gd, best_d = d;
  }

  // Taylor test along the direction of largest g·d: halve h until the remainder nears round-off.
  const double h_taylor = std::min(0.05 * lbar, step_bound);
  double gd = 0;
  for (std::size_t i = 0; i < n; ++i) gd += g[i] * best_d[i];
  const double roundoff = 1e-15 * std::max(std::abs(out.energy), 1.0) * 64;
  double h = h_taylor;
  for (int tries = 0; tries < 60 && out.steps.size() < 12; ++tries, h *= 0.5) {
    const double r = std::abs(energy_at(best_d, h) - out.energy - h * gd);
    if (!std::isfinite(r)) continue;  // the step left a limit: try a smaller one
    out.steps.push_back(h);
    out.remainders.push_back(r);
    if (r < 1e3 * roundoff) break;
  }
  out.linear = out.remainders.size() == 1 && out.remainders.front() < 1e3 * roundoff;
  // The slope of the finest halving whose remainders are still well above round-off.
  out.taylor_slope = NAN;
  for (std::size_t i = 1; i < out.remainders.size(); ++i) {
    if (out.remainders[i] < 1e3 * roundoff || out.remainders[i] <= 0) break;
    out.taylor_slope = std::log2(out.remainders[i - 1] / out.remainders[i]);
  }
  return out;
}

}  // namespace rbc::energy

// Sphere of radius R at levels 3–6: the discrete measures against the continuum.
// Measured (docs: src/energy/README.md, "Sphere convergence"):
//   level  A/4πR² − 1   V/(4πR³/3) − 1   ΔA/(8πR D0) − 1   U_b/(8π kb) − 1
//   3      −4.77e-3     −8.61e-3         −1.59e-3          +1.573e-2
//   4      −1.20e-3     −2.16e-3         −3.98e-4          +1.528e-2
//   5      −2.99e-4     −5.41e-4         −9.97e-5          +1.534e-2
//   6      −7.48e-5     −1.35e-4         −2.49e-5          +1.545e-2
// A, V and ΔA converge at second order (error ÷4 per level). The edge bending energy does not
// converge to 8π kb on the icosphere: it settles 1.5 % high, because m_j scatters from edge to
// edge on the irregular mesh and U_b ∝ Σ m_j² a_j^s sees that variance (the mean m̄ → 2/R does
// converge). This is a property of the discretisation, asserted here so a change shows up.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/shape_measures.h"
#include "energy/model.h"
#include "mesh/shapes.h"

using namespace rbc;

namespace {

struct Errors {
  double area, volume, delta_a, bending, mean_curvature;
};

Errors sphere_errors(int level, double R) {
  const auto s = mesh::ellipsoid(level, R, R, R);
  geometry::Geometry g(s.mesh);
  g.update(s.x, geometry::kAngles | geometry::kVolume);
  energy::ModelParams p;
  for (const auto& i : energy::properties()) p.set_law(i.property, energy::LawKind::Off);
  p.set_law(energy::Property::Bending, energy::LawKind::Quadratic);
  energy::Model model(s.mesh, s.x, p, false);
  const double D0 = 0.002;
  return {g.total_area() / (4 * M_PI * R * R) - 1, g.volume() / (4 * M_PI * R * R * R / 3) - 1,
          g.delta_a(D0) / (8 * M_PI * R * D0) - 1, model.evaluate(s.x).total / (8 * M_PI * p.kb) - 1,
          analysis::measure_shape(g, D0, 0).mean_curvature * R / 2 - 1};
}

TEST(Sphere, MeasuresConvergeAtSecondOrderAndBendingSettlesWithinTwoPercent) {
  const double R = 3.0;
  Errors prev{};
  for (int level = 3; level <= 6; ++level) {
    const Errors e = sphere_errors(level, R);
    SCOPED_TRACE("level " + std::to_string(level));
    const double bound = 0.08 / std::pow(4.0, level - 1);  // level 1: |A error| 7.2e-2
    EXPECT_LT(std::abs(e.area), bound);
    EXPECT_LT(std::abs(e.volume), 2 * bound);
    EXPECT_LT(std::abs(e.delta_a), 0.5 * bound);
    EXPECT_GT(e.bending, 0.0145);
    EXPECT_LT(e.bending, 0.0160);
    EXPECT_LT(std::abs(e.mean_curvature), 0.005);
    if (level > 3) {
      EXPECT_NEAR(prev.area / e.area, 4.0, 0.05);
      EXPECT_NEAR(prev.volume / e.volume, 4.0, 0.05);
      EXPECT_NEAR(prev.delta_a / e.delta_a, 4.0, 0.05);
    }
    prev = e;
  }
}

TEST(Sphere, BendingEnergyIsIndependentOfRadius) {
  EXPECT_NEAR(sphere_errors(4, 1.0).bending, sphere_errors(4, 7.0).bending, 1e-12);
}

}  // namespace

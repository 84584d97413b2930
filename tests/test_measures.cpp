// Shape diagnostics (docs/model.md §3, §9): asphericity, diameter, thicknesses, averages.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/shape_measures.h"
#include "geometry/hinge_angle.h"
#include "mesh/shapes.h"

using namespace rbc;

namespace {

analysis::ShapeMeasures measure(const mesh::Surface& s) {
  geometry::Geometry g(s.mesh);
  g.update(s.x, geometry::kAngles | geometry::kVolume);
  return analysis::measure_shape(g, 0.002, 0);
}

TEST(Measures, SphereIsRoundAndHasReducedVolumeOne) {
  const auto m = measure(mesh::ellipsoid(5, 2, 2, 2));
  EXPECT_NEAR(m.asphericity_gyration, 0, 1e-6);
  EXPECT_NEAR(m.reduced_volume, 1, 1e-3);
  // A sphere's principal axes are arbitrary (degenerate eigenvalues): the vertex farthest from the
  // chosen axis lies within half an edge of its equator, so D and h are exact only to ~1e-4.
  EXPECT_NEAR(m.diameter, 4, 1e-3);
  EXPECT_NEAR(m.h_max, 4, 1e-3);
  EXPECT_NEAR(m.mean_curvature, 1.0, 1e-3);  // m = 2/R
}

TEST(Measures, StressFreeSpheroidMatchesModel) {
  const auto m = measure(mesh::stress_free_spheroid(4, 140, 0.94));
  EXPECT_NEAR(m.asphericity_gyration, 0.0647, 1e-4);  // docs/model.md §9
  EXPECT_NEAR(m.asphericity_inertia, m.asphericity_gyration / 4, 1e-12);
  EXPECT_NEAR(m.reduced_volume, 0.9397, 1e-4);
  EXPECT_NEAR(m.diameter, 2 * 3.822692 * 1.000598, 1e-4);
  EXPECT_NEAR(m.h_max, 2 * 2.392029 * 1.000598, 1e-3);
  EXPECT_NEAR(m.h_min, m.h_max, 1e-9);  // convex: no dimple
  EXPECT_NEAR(m.mean_length, 0.2559, 1e-4);
  EXPECT_NEAR(m.mean_area, 140.0 / 5120, 1e-12);
}

// Evans–Fung biconcave disc: z(ρ) = ±(R/2) √(1 − r²)(c0 + c2 r² + c4 r⁴), r = ρ/R.
TEST(Measures, BiconcaveDiscHasKnownDiameterAndThicknesses) {
  const double R = 3.91, c0 = 0.207, c2 = 2.003, c4 = -1.123;
  auto s = mesh::unit_icosphere(6);
  for (std::size_t i = 0; i < s.x.size(); i += 3) {
    const double r = std::hypot(s.x[i], s.x[i + 1]), z = s.x[i + 2];
    s.x[i] *= R, s.x[i + 1] *= R;
    s.x[i + 2] = (z >= 0 ? 1 : -1) * 0.5 * R * std::abs(z) * (c0 + c2 * r * r + c4 * r * r * r * r);
  }
  double hmax = 0;
  for (double r = 0; r < 1; r += 1e-4)
    hmax = std::max(hmax, R * std::sqrt(1 - r * r) * (c0 + c2 * r * r + c4 * r * r * r * r));
  const auto m = measure(s);
  EXPECT_NEAR(m.diameter, 2 * R, 1e-9);
  EXPECT_NEAR(m.h_min, R * c0, 0.01 * R * c0);  // centre thickness
  EXPECT_NEAR(m.h_max, hmax, 0.01 * hmax);
  EXPECT_GT(m.asphericity_gyration, 0.1);
}

// The SFS is mirror symmetric through z = 0 to the last bit (the icosahedron is, and every step
// after it acts alike on ±z). One vertex of the upper half, off the extremes, moved up by d then
// leaves its mirror image and its partner's each d from the nearest vertex: the asymmetry is d/D,
// to the ~0.3 % by which the move tilts the principal axes that define the mirror plane.
TEST(Measures, MirrorAsymmetryIsTheDisplacementOfOneVertexOverTheDiameter) {
  auto s = mesh::stress_free_spheroid(4, 140, 0.94);
  EXPECT_LT(measure(s).mirror_asymmetry, 1e-15);
  double zmax = 0;
  for (std::size_t i = 2; i < s.x.size(); i += 3) zmax = std::max(zmax, s.x[i]);
  std::size_t moved = 0;
  for (std::size_t i = 2; i < s.x.size(); i += 3)
    if (s.x[i] > 0.3 * zmax && s.x[i] < 0.5 * zmax) moved = i;
  ASSERT_GT(moved, 0u);
  const double d = 1e-4;
  s.x[moved] += d;
  const auto m = measure(s);
  EXPECT_NEAR(m.mirror_asymmetry * m.diameter, d, 0.01 * d);
}

}  // namespace

// The table-based hinge angle against atan2 on the unit circle: every angle from −π to π (the
// table's range, its fallback and the switch between them at |θ| = π/2), tiny angles, and ±0.
TEST(HingeAngle, MatchesAtan2OnTheUnitCircle) {
  double worst = 0;
  for (int i = -200000; i <= 200000; ++i) {
    const double theta = M_PI * i / 200000.0;
    const double s = std::sin(theta), c = std::cos(theta);
    worst = std::max(worst, std::abs(rbc::geometry::hinge_angle(s, c) - std::atan2(s, c)));
  }
  EXPECT_LT(worst, 5e-16);
  for (double theta : {1e-12, 1e-6, -1e-6, M_PI / 2, -M_PI / 2})
    EXPECT_NEAR(rbc::geometry::hinge_angle(std::sin(theta), std::cos(theta)), theta, 4e-16 * std::abs(theta)) << theta;
  for (double theta : {1e-300, 1e-30, 1e-20, 0.031, 0.032, 0.4}) {  // odd, and the first piece's edge
    EXPECT_EQ(rbc::geometry::hinge_angle(-std::sin(theta), std::cos(theta)),
              -rbc::geometry::hinge_angle(std::sin(theta), std::cos(theta)));
    EXPECT_NEAR(rbc::geometry::hinge_angle(std::sin(theta), std::cos(theta)), theta, 4e-16 * theta) << theta;
  }
  EXPECT_EQ(rbc::geometry::hinge_angle(0.0, 1.0), 0.0);
}

// The batched form (the caller's quotient, geometry.cpp) is the one-hinge form bit for bit, and its
// quotient stays finite where the hinge folds flat (c = −1, where the atan2 fallback is used).
TEST(HingeAngle, FromTheCallersQuotientIsTheSameAngle) {
  for (int i = -2000; i <= 2000; ++i) {
    const double theta = M_PI * i / 2000.0;
    const double s = std::sin(theta), c = std::cos(theta);
    EXPECT_EQ(rbc::geometry::hinge_angle(s, c, rbc::geometry::hinge_quotient(s, c)), rbc::geometry::hinge_angle(s, c))
        << theta;
  }
  EXPECT_TRUE(std::isfinite(rbc::geometry::hinge_quotient(0.0, -1.0)));
  EXPECT_EQ(rbc::geometry::hinge_angle(0.0, -1.0, rbc::geometry::hinge_quotient(0.0, -1.0)), M_PI);
}

// The shape classifier on meshes built for the purpose: each synthetic shape has a known class,
// so the classifier's verdict and its criteria can be checked without running the model.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analysis/shape_class.h"
#include "mesh/shapes.h"

using namespace rbc;

namespace {

// The unit icosphere with every vertex mapped by f(x, y, z) → (X, Y, Z).
mesh::Surface mapped(int level, const std::function<void(double*)>& f) {
  mesh::Surface s = mesh::unit_icosphere(level);
  for (std::size_t i = 0; i < s.x.size(); i += 3) f(&s.x[i]);
  return s;
}

// Evans–Fung biconcave disc (the classic fit to red cells), diameter 2·3.91 µm.
mesh::Surface biconcave_disc(int level) {
  return mapped(level, [](double* p) {
    const double R = 3.91, r2 = p[0] * p[0] + p[1] * p[1];
    const double z = 0.5 * R * p[2] * (0.207 + 2.003 * r2 - 1.123 * r2 * r2);
    p[0] *= R, p[1] *= R, p[2] = z;
  });
}

// An oblate ellipsoid whose points are all lowered by depth·(1 − ρ²): the upper face becomes
// concave (the cup), the lower one bulges (convex), the wall keeps its thickness.
mesh::Surface cup(int level, double radius, double depth) {
  return mapped(level, [=](double* p) {
    const double r2 = p[0] * p[0] + p[1] * p[1];
    p[0] *= radius, p[1] *= radius, p[2] = 1.2 * p[2] - depth * (1 - r2);
  });
}

// A sphere of radius 3.34 µm with `n` Gaussian spicules on Fibonacci directions.
mesh::Surface bumpy_sphere(int level, int n, double height, double width) {
  return mapped(level, [=](double* p) {
    double r = 1;
    for (int k = 0; k < n; ++k) {
      const double z = 1 - (2 * k + 1.0) / n, rho = std::sqrt(1 - z * z), phi = k * M_PI * (3 - std::sqrt(5.0));
      const double c = p[0] * rho * std::cos(phi) + p[1] * rho * std::sin(phi) + p[2] * z;
      r += height * std::exp(-(1 - c) / (width * width));
    }
    for (int i = 0; i < 3; ++i) p[i] *= 3.34 * r;
  });
}

analysis::ShapeClass classify(const mesh::Surface& s) {
  return analysis::classify_shape(s.mesh, s.x);
}

TEST(ShapeClass, BiconcaveDiscIsADiscocyte) {
  for (int level : {3, 4}) {
    const auto c = classify(biconcave_disc(level));
    EXPECT_EQ(c.family, "discocyte") << "level " << level;
    EXPECT_EQ(c.subclass, "D");
    EXPECT_EQ(c.concave_regions, 2);
    EXPECT_TRUE(c.opposite_dimples);
    EXPECT_EQ(c.spicules, 0);
    EXPECT_LT(c.crenation, 0.05);  // axisymmetric up to the icosphere's own facets
  }
}

// An oval outline is not a crenated one: the same disc stretched to 1.3 : 1 is still a discocyte.
TEST(ShapeClass, OvalDiscIsNotCrenated) {
  mesh::Surface s = biconcave_disc(4);
  for (std::size_t i = 0; i < s.x.size(); i += 3) s.x[i] *= 1.3;
  const auto c = classify(s);
  EXPECT_LT(c.crenation, 0.05);
  EXPECT_EQ(c.subclass, "D") << "crenation " << c.crenation;
}

TEST(ShapeClass, CupsAreStomatocytesAndDeeperCupsRankDeeper) {
  const auto shallow = classify(cup(4, 3.9, 1.5)), deep = classify(cup(4, 5.0, 4.0));
  EXPECT_EQ(shallow.family, "stomatocyte");
  EXPECT_EQ(deep.family, "stomatocyte");
  EXPECT_EQ(shallow.concave_regions, 1);
  EXPECT_FALSE(shallow.opposite_dimples);
  // Depth of the graph construction: rim top c²/(4d), centre c − d, bottom −c − d (c = 1.2).
  auto expected = [](double d) { return (1.44 / (4 * d) - (1.2 - d)) / (1.44 / (4 * d) + 1.2 + d); };
  EXPECT_NEAR(shallow.cup_depth, expected(1.5), 0.03);
  EXPECT_NEAR(deep.cup_depth, expected(4.0), 0.03);
  EXPECT_EQ(shallow.subclass, "S I");  // a wide, deep bowl: S II; the same bowl made round is S III or S IV
  EXPECT_EQ(deep.subclass, "S II") << "asphericity " << deep.asphericity << ", depth " << deep.cup_depth;
  EXPECT_GT(shallow.cup_opening, 0.4);
}

TEST(ShapeClass, SpiculatedSphereIsAnEchinocyteWithItsSpiculesCounted) {
  for (int n : {12, 20}) {
    const auto c = classify(bumpy_sphere(5, n, 0.25, 0.12));
    EXPECT_EQ(c.family, "echinocyte") << n << " spicules";
    EXPECT_EQ(c.spicules, n);
    EXPECT_EQ(c.subclass, "E IV");  // a near-spherical body
    EXPECT_LT(c.roughness, analysis::kRough);
  }
}

// Spicule size on the bumpy sphere: r = R0 (1 + H e^{−(1−cos α)/w²}), a Gaussian of angular width w
// and height H R0 (R0 = 3.34 µm). The foot is where the curvature falls to the body's, a fixed
// multiple of w, so the measured height is a fixed fraction of H R0 (below it: the foot is raised)
// that grows in proportion to H, and the base width grows with w.
TEST(ShapeClass, SpiculeHeightAndBaseWidthFollowTheBumps) {
  const auto base = classify(bumpy_sphere(5, 12, 0.25, 0.12));
  const auto taller = classify(bumpy_sphere(5, 12, 0.35, 0.12));
  const auto wider = classify(bumpy_sphere(5, 12, 0.25, 0.15));
  for (const auto* c : {&base, &taller, &wider}) ASSERT_EQ(c->spicules_measured, 12);
  EXPECT_GT(base.spicule_height, 0.4 * 0.25 * 3.34);
  EXPECT_LT(base.spicule_height, 0.25 * 3.34);
  EXPECT_NEAR(taller.spicule_height / base.spicule_height, 0.35 / 0.25, 0.15);
  EXPECT_NEAR(wider.spicule_base_width / base.spicule_base_width, 0.15 / 0.12, 0.15);
  EXPECT_GT(base.spicule_base_width, 2 * 0.12 * 3.34);  // at least one angular width across each side
  const auto none = classify(mapped(4, [](double* q) { q[0] *= 3.34, q[1] *= 3.34, q[2] *= 3.34; }));
  EXPECT_EQ(none.spicules_measured, 0);
  EXPECT_TRUE(std::isnan(none.spicule_height));
}

TEST(ShapeClass, SmoothSphereAndEllipsoidHaveNoSpiculesOrDimples) {
  const auto sphere = classify(mapped(4, [](double* p) { p[0] *= 3.34, p[1] *= 3.34, p[2] *= 3.34; }));
  EXPECT_EQ(sphere.family, "spherocyte");
  EXPECT_NEAR(sphere.h_max, 1.0, 0.2);  // h = H·R is 1 on a sphere (the 12 five-valent vertices differ)
  EXPECT_NEAR(sphere.h_min, 1.0, 0.2);
  const auto oblate = classify(mapped(4, [](double* p) { p[0] *= 3.8, p[1] *= 3.8, p[2] *= 2.4; }));
  EXPECT_EQ(oblate.family, "other");
  EXPECT_EQ(oblate.subclass, "convex");
}

TEST(ShapeClass, FlatTriangleWithSharpCornersIsAPlateNotAnEchinocyte) {
  // An oblate ellipsoid whose outline is pulled out at three azimuths into sharp corners.
  const auto c = classify(mapped(4, [](double* p) {
    const double phi = std::atan2(p[1], p[0]), r = 4.0 * (1 + 0.45 * std::pow(std::cos(1.5 * phi), 8));
    p[0] *= r, p[1] *= r, p[2] *= 1.0;
  }));
  EXPECT_EQ(c.subclass, "polygonal plate")
      << c.spicules << " spicules, crenation " << c.crenation << ", asphericity " << c.asphericity;
}

// Roughness is a fourth-order residual of h: a smooth feature w edges wide leaves ~h (l/w)⁴ of it,
// 1/16 as much at each finer level, while vertex noise of a fixed fraction of an edge (here up to
// 2 % per coordinate) leaves ~a/l², twice as much. The spicules: 30 Gaussians 0.25 µm (σ) wide on
// the sphere, one edge at level 4, two at level 5. (The measure used before, h minus its
// twice-averaged value, fell by only 2.2× on them and failed all three checks.)
TEST(ShapeClass, RoughnessFadesForResolvedSpiculesNotForVertexNoise) {
  auto noisy = [](int level) {
    auto s = mapped(level, [](double* p) { p[0] *= 3.34, p[1] *= 3.34, p[2] *= 3.34; });
    const double edge = 3.34 * 1.2 / (1 << level);  // the icosphere's mean edge on the sphere
    mesh::perturb(s.x, 0.02 * edge, 7);
    return classify(s).roughness;
  };
  const double smooth4 = classify(bumpy_sphere(4, 30, 0.3, 0.075)).roughness;
  const double smooth5 = classify(bumpy_sphere(5, 30, 0.3, 0.075)).roughness;
  const double noise4 = noisy(4), noise5 = noisy(5);
  EXPECT_LT(smooth5, smooth4 / 6) << smooth4 << " → " << smooth5;
  EXPECT_GT(noise5, noise4) << noise4 << " → " << noise5;
  EXPECT_LT(smooth5, noise5 / 10) << "spicules " << smooth5 << ", noise of 2 % of an edge " << noise5;
}

TEST(ShapeClass, VertexScaleNoiseIsCrumplingNotSpicules) {
  auto s = mapped(4, [](double* p) { p[0] *= 3.34, p[1] *= 3.34, p[2] *= 3.34; });
  mesh::perturb(s.x, 0.08, 7);  // about a third of an edge, at every vertex
  const auto c = classify(s);
  EXPECT_EQ(c.subclass, "crumpled");
  EXPECT_GT(c.roughness, analysis::kRough);
}

}  // namespace

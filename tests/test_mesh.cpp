// Procedural meshes, topology checks and the CGAL tools.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/shape_measures.h"
#include "mesh/cgal_tools.h"
#include "mesh/shapes.h"
#include "util/error.h"

using namespace rbc;

namespace {

TEST(Icosphere, CountsAndEulerCharacteristicAtLevels1To6) {
  for (int level = 1; level <= 6; ++level) {
    const auto s = mesh::unit_icosphere(level);
    const int p = 1 << (2 * level);  // 4^level
    EXPECT_EQ(s.mesh.num_vertices(), 10 * p + 2);
    EXPECT_EQ(s.mesh.num_faces(), 20 * p);
    EXPECT_EQ(s.mesh.num_edges(), 30 * p);
    EXPECT_EQ(s.mesh.euler_characteristic(), 2);
    for (std::size_t i = 0; i < s.x.size(); i += 3) ASSERT_NEAR(std::hypot(s.x[i], s.x[i + 1], s.x[i + 2]), 1.0, 1e-14);
  }
}

// The one-pass edge sums of a history row are the separate passes' sums bit for bit (each is
// summed in the same order), on a surface with hinges of both signs, with and without the DIAD
// smoothing; the curvature sum is checked against its own loop.
TEST(Geometry, EdgeSumsAreTheSeparatePassesBitForBit) {
  const auto s = mesh::stress_free_spheroid(3, 140, 0.94);
  std::vector<double> x = s.x;
  for (std::size_t i = 0; i < x.size(); i += 3) x[i + 2] *= std::cos(0.8 * x[i]);  // dents: θ < 0 somewhere
  geometry::Geometry g(s.mesh);
  g.update(x, geometry::kAngles | geometry::kVolume);
  int negative = 0;
  double m = 0;
  for (int j = 0; j < s.mesh.num_edges(); ++j) {
    negative += g.angle(j) < 0;
    m += g.angle(j) * g.length(j) * g.inverse_edge_area(j);
  }
  ASSERT_GT(negative, 0);
  for (double eps : {0.0, 1e-3}) {
    const geometry::Geometry::EdgeSums sums = g.edge_sums(0.002, eps);
    EXPECT_EQ(sums.delta_a, g.delta_a(0.002));
    EXPECT_EQ(sums.delta_a_prime, g.delta_a_prime(0.002, eps)) << eps;
    EXPECT_EQ(sums.curvature, m);
    EXPECT_EQ(sums.length / s.mesh.num_edges(), g.mean_length());
  }
  EXPECT_NE(g.edge_sums(0.002, 0).delta_a_prime, g.edge_sums(0.002, 1e-3).delta_a_prime);
}

TEST(StressFreeSpheroid, Level4MatchesModelSection2) {
  const auto sp = mesh::oblate_spheroid(140, 0.94);
  EXPECT_NEAR(sp.a, 3.822692, 2e-6);
  EXPECT_NEAR(sp.c, 2.392029, 2e-6);
  const auto s = mesh::stress_free_spheroid(4, 140, 0.94);
  geometry::Geometry g(s.mesh);
  g.update(s.x, geometry::kAngles | geometry::kVolume);
  EXPECT_NEAR(g.total_area(), 140.0, 1e-10);
  EXPECT_NEAR(g.volume(), 146.364, 1e-3);
  EXPECT_NEAR(g.delta_a(0.002), 0.17035, 1e-5);
  EXPECT_NEAR(g.delta_a_prime(0.002, 0), 0.17035, 1e-5);
  double lmin = 1e9, lmax = 0, tmin = 1e9, tmax = -1e9;
  for (int j = 0; j < s.mesh.num_edges(); ++j) {
    lmin = std::min(lmin, g.length(j)), lmax = std::max(lmax, g.length(j));
    tmin = std::min(tmin, g.angle(j)), tmax = std::max(tmax, g.angle(j));
  }
  EXPECT_NEAR(lmin, 0.166, 1e-3);
  EXPECT_NEAR(lmax, 0.316, 1e-3);
  EXPECT_GT(tmin, 0.018);  // all hinges convex: docs/model.md §2 "all θ > 0 (0.019…0.080)"
  EXPECT_LT(tmax, 0.081);
}

std::vector<double> tet_x() {
  return {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
}

void expect_refused(int nv, std::vector<mesh::Face> faces, const std::string& needle) {
  try {
    mesh::TriMesh m(nv, std::move(faces), "case.off");
    FAIL() << "accepted a bad mesh";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("case.off"), std::string::npos) << e.what();
  }
}

TEST(TriMesh, RefusesOpenFlippedNonManifoldAndBadIndices) {
  expect_refused(4, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}}, "open mesh");
  expect_refused(4, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 3, 2}}, "same direction");
  expect_refused(4, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 9}}, "outside 0..3");
  expect_refused(4, {{0, 2, 1}, {0, 1, 3}, {0, 3, 3}, {1, 2, 3}}, "repeats a vertex");
  expect_refused(7, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}},
                 "non-manifold vertex 0");
}

TEST(TriMesh, EdgeTableFollowsTheHingeConvention) {
  const mesh::TriMesh m(4, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
  ASSERT_EQ(m.num_edges(), 6);
  for (const mesh::Edge& e : m.edges()) {
    // Face A traverses v1→v2 with wing w3; face B traverses v2→v1 with wing w4.
    auto traverses = [&](int f, int a, int b, int w) {
      const auto& t = m.faces()[f];
      for (int k = 0; k < 3; ++k)
        if (t[k] == a && t[(k + 1) % 3] == b && t[(k + 2) % 3] == w) return true;
      return false;
    };
    EXPECT_TRUE(traverses(e.fa, e.v1, e.v2, e.w3));
    EXPECT_TRUE(traverses(e.fb, e.v2, e.v1, e.w4));
  }
}

// Each face lists its own three edges, the one opposite corner k at k (backprop adds each edge's
// gradients through the corners in that order), checked against the edges' end vertices rather
// than the table's construction.
TEST(TriMesh, FaceEdgesAreEachFacesOwnThreeEdgesOppositeTheirCorners) {
  const auto s = mesh::unit_icosphere(2);
  const mesh::TriMesh& m = s.mesh;
  ASSERT_EQ(static_cast<int>(m.face_edges().size()), m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto& fe = m.face_edges()[f];
    EXPECT_NE(fe[0], fe[1]);
    EXPECT_NE(fe[1], fe[2]);
    EXPECT_NE(fe[0], fe[2]);
    for (int k = 0; k < 3; ++k) {
      const int j = fe[k];
      const mesh::Edge& e = m.edges()[j];
      int shared = 0;
      for (int v : m.faces()[f]) shared += (v == e.v1) + (v == e.v2);
      EXPECT_EQ(shared, 2) << "face " << f << " edge " << j;
      EXPECT_TRUE(e.fa == f || e.fb == f) << "face " << f << " edge " << j;
      const int corner = m.faces()[f][k];
      EXPECT_TRUE(corner != e.v1 && corner != e.v2) << "face " << f << " corner " << k << " edge " << j;
    }
  }
}

// The edges are numbered where the face list first reaches them (each face's new edges are the
// next ones in the list), checked against each face's own edges on a mesh whose face list is
// shuffled, so that the order is not the icosphere's by construction.
TEST(TriMesh, EdgesAreNumberedInTheOrderTheFacesFirstReachThem) {
  const auto s = mesh::unit_icosphere(2);
  std::vector<mesh::Face> faces = s.mesh.faces();
  for (std::size_t i = 0; i < faces.size(); ++i) std::swap(faces[i], faces[(7 * i + 3) % faces.size()]);
  const mesh::TriMesh m(s.mesh.num_vertices(), faces);
  int reached = 0;
  std::vector<bool> seen(m.num_edges(), false);
  for (int f = 0; f < m.num_faces(); ++f) {
    std::vector<int> first;  // the edges face f reaches first
    for (int j : m.face_edges()[f])
      if (!seen[j]) first.push_back(j), seen[j] = true;
    std::sort(first.begin(), first.end());
    for (int j : first) EXPECT_EQ(j, reached++) << "face " << f;
  }
  EXPECT_EQ(reached, m.num_edges());
}

TEST(CheckGeometry, RefusesNaNDegenerateAndInwardMeshes) {
  const mesh::TriMesh m(4, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
  auto x = tet_x();
  EXPECT_NO_THROW(mesh::check_geometry(m, x, "t"));
  x[4] = NAN;
  EXPECT_THROW(mesh::check_geometry(m, x, "t"), InputError);
  x = tet_x();
  x[6] = 2, x[7] = 0;  // vertex 2 on the line of 0 and 1: face (0, 2, 1) degenerate
  EXPECT_THROW(mesh::check_geometry(m, x, "t"), InputError);
  x = tet_x();
  for (double& v : x) v = -v;  // point reflection: every face now faces inward
  try {
    mesh::check_geometry(m, x, "t");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("counter-clockwise"), std::string::npos);
  }
}

TEST(Cgal, RemeshingHitsTheVertexCountAndKeepsAValidSurface) {
  const auto s = mesh::stress_free_spheroid(3, 140, 0.94);
  const double h = mesh::edge_length_for_vertices(140, 2000);
  const auto r = mesh::remesh_isotropic(s, h);
  EXPECT_NEAR(r.mesh.num_vertices(), 2000, 400);
  EXPECT_EQ(r.mesh.euler_characteristic(), 2);
  EXPECT_EQ(mesh::count_self_intersections(r.mesh, r.x), 0);
  EXPECT_NO_THROW(mesh::check_geometry(r.mesh, r.x, "remeshed"));
  EXPECT_NEAR(geometry::total_area(r.mesh, r.x), 140, 1.5);
}

TEST(Cgal, DetectsSelfIntersection) {
  auto s = mesh::ellipsoid(2, 1, 1, 1);
  EXPECT_EQ(mesh::count_self_intersections(s.mesh, s.x), 0);
  // Push the north-most vertex through the south pole.
  int top = 0;
  for (int i = 0; i < s.mesh.num_vertices(); ++i)
    if (s.x[3 * i + 2] > s.x[3 * top + 2]) top = i;
  s.x[3 * top + 2] = -1.5;
  EXPECT_GT(mesh::count_self_intersections(s.mesh, s.x), 0);
}

}  // namespace

// Coarse-to-fine (app/multilevel.h): the icosphere levels nest, so a coarse shape carried to the
// next level by prolong() keeps its vertices and puts every new one at the midpoint of its edge;
// a mesh that is not such a subdivision is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "app/multilevel.h"
#include "mesh/shapes.h"

using namespace rbc;

// Level 2 carried to level 3: the unit icosphere's level-3 vertices are the normalised midpoints
// of level 2's edges, so the prolonged ones are those before normalising: same direction, radius
// below 1 by the chord's sagitta.
TEST(Multilevel, ProlongKeepsTheCoarseVerticesAndPutsTheRestAtEdgeMidpoints) {
  const mesh::Surface coarse = mesh::unit_icosphere(2), fine = mesh::unit_icosphere(3);
  const int nc = coarse.mesh.num_vertices();
  ASSERT_EQ(fine.mesh.num_vertices(), nc + coarse.mesh.num_edges());
  const std::vector<double> x = app::prolong(fine.mesh, nc, coarse.x);
  ASSERT_EQ(x.size(), fine.x.size());
  for (int i = 0; i < 3 * nc; ++i) EXPECT_EQ(x[i], coarse.x[i]);
  for (int v = nc; v < fine.mesh.num_vertices(); ++v) {
    const double r = std::sqrt(x[3 * v] * x[3 * v] + x[3 * v + 1] * x[3 * v + 1] + x[3 * v + 2] * x[3 * v + 2]);
    EXPECT_GT(r, 0.97) << v;  // half an edge of ~0.3 off the unit sphere
    EXPECT_LT(r, 1.0) << v;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x[3 * v + k] / r, fine.x[3 * v + k], 1e-12) << v;
  }
}

TEST(Multilevel, ProlongRefusesAMeshThatIsNotASubdivision) {
  const mesh::Surface a = mesh::unit_icosphere(3), b = mesh::unit_icosphere(2);
  // Level 3 as if its first 100 vertices were a coarse mesh: some vertex has no two coarse neighbours.
  EXPECT_THROW(app::prolong(a.mesh, 100, std::vector<double>(a.x.begin(), a.x.begin() + 300)), std::invalid_argument);
  EXPECT_THROW(app::prolong(b.mesh, 12, std::vector<double>(30, 0.0)), std::invalid_argument);  // sizes
}

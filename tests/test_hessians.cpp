// The constraint Hessians of Ipopt's Lagrangian (total area, volume) against central differences
// of their analytic gradients, column by column.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "energy/measures.h"
#include "geometry/hessians.h"
#include "support_meshes.h"

using namespace rbc;

namespace {

using Gradient = std::function<void(const geometry::Geometry&, energy::AdjointSink&)>;

std::vector<double> gradient(const mesh::TriMesh& mesh, const std::vector<double>& x, const Gradient& chain) {
  geometry::Geometry g(mesh);
  g.update(x, geometry::kAngles | geometry::kVolume);
  geometry::Adjoint adj;
  adj.reset(mesh);
  energy::AdjointSink sink{adj};
  chain(g, sink);
  std::vector<double> out(x.size(), 0.0);
  g.backprop(adj, out);
  return out;
}

// Dense symmetric Hessian from the lower blocks.
std::vector<double> dense(const mesh::TriMesh& mesh, const std::vector<double>& x,
                          void (*hessian)(const mesh::TriMesh&, std::span<const double>,
                                          const geometry::HessianBlock&)) {
  const std::size_t n = x.size();
  std::vector<double> H(n * n, 0.0);
  hessian(mesh, x, [&](int a, int b, const double* m) {
    EXPECT_GE(a, b);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        H[(3 * a + i) * n + 3 * b + j] += m[3 * i + j];
        if (a != b) H[(3 * b + j) * n + 3 * a + i] += m[3 * i + j];
      }
  });
  return H;
}

void expect_hessian_matches(const std::vector<double>& H, const mesh::TriMesh& mesh, const std::vector<double>& x,
                            const Gradient& chain) {
  const std::size_t n = x.size();
  const double h = 1e-5;
  double worst = 0, scale = 0;
  for (std::size_t c = 0; c < n; ++c) {
    std::vector<double> xp = x, xm = x;
    xp[c] += h, xm[c] -= h;
    const auto gp = gradient(mesh, xp, chain), gm = gradient(mesh, xm, chain);
    for (std::size_t r = 0; r < n; ++r) {
      const double fd = (gp[r] - gm[r]) / (2 * h);
      worst = std::max(worst, std::abs(fd - H[r * n + c]));
      scale = std::max(scale, std::abs(fd));
    }
  }
  EXPECT_LT(worst, 1e-7 * scale) << "largest entry " << scale;
}

const Gradient kArea = [](const geometry::Geometry& g, energy::AdjointSink& s) {
  energy::TotalAreaMeasure{}.chain(g, 1.0, s);
};
const Gradient kVolume = [](const geometry::Geometry& g, energy::AdjointSink& s) {
  energy::VolumeMeasure{}.chain(g, 1.0, s);
};

TEST(ConstraintHessians, AreaAndVolumeMatchDifferencesOfTheirGradients) {
  const test::PerturbedSfs m(1, 0.05);  // 42 vertices: the dense check stays cheap
  expect_hessian_matches(dense(m.sfs.mesh, m.x, geometry::total_area_hessian), m.sfs.mesh, m.x, kArea);
  expect_hessian_matches(dense(m.sfs.mesh, m.x, geometry::volume_hessian), m.sfs.mesh, m.x, kVolume);
}

TEST(ConstraintHessians, ObeyEulersRuleForHomogeneousFunctions) {
  // A is homogeneous of degree 2 and V of degree 3, so H x = (degree − 1) ∇Q.
  const test::PerturbedSfs m(1, 0.05);
  const std::size_t n = m.x.size();
  const auto check = [&](const std::vector<double>& H, const Gradient& chain, double degree) {
    const auto g = gradient(m.sfs.mesh, m.x, chain);
    for (std::size_t r = 0; r < n; ++r) {
      double hx = 0;
      for (std::size_t c = 0; c < n; ++c) hx += H[r * n + c] * m.x[c];
      EXPECT_NEAR(hx, (degree - 1) * g[r], 1e-10 * (1 + std::abs(g[r])));
    }
  };
  check(dense(m.sfs.mesh, m.x, geometry::total_area_hessian), kArea, 2);
  check(dense(m.sfs.mesh, m.x, geometry::volume_hessian), kVolume, 3);
}

}  // namespace

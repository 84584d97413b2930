// The stretching load (docs/model.md §12): its gradient is the force on each patch and nothing
// else, the forces sum to zero, it adds no Gauss–Newton curvature, it passes the same
// finite-difference and Taylor checks as every term, and a sphere held by springs alone
// stretches further the harder it is pulled, with dE*/dF = −S at each equilibrium.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/stretch_measures.h"
#include "energy/gradient_check.h"
#include "energy/load_patches.h"
#include "mesh/shapes.h"
#include "solver/solver.h"
#include "support_meshes.h"
#include "util/error.h"

using namespace rbc;
using energy::LawKind;
using energy::Property;

namespace {

constexpr double kPerPn = 1e-12 / 4.142e-15;  // ε/µm in one pN (1e-12 N / (4.142e-21 J / 1e-6 m)) = 241.43

energy::ModelParams load_only(double force, std::array<double, 3> axis = {1, 0, 0}) {
  energy::ModelParams p = test::only(Property::Load, LawKind::Linear);
  p.load_force = force;
  p.load_axis = axis;
  return p;
}

struct BlockCounter final : energy::BlockSink {
  int blocks = 0;
  void add(int, int, const double*) override { ++blocks; }
};

TEST(Load, GradientIsMinusTheForceSharedOverEachPatchAndSumsToZero) {
  test::PerturbedSfs m(3, 0.01);
  const std::array<double, 3> axis = {0.6, 0.0, 0.8};
  const double F = 100 * kPerPn;
  energy::Model model(m.sfs.mesh, m.sfs.x, load_only(F, axis), true);
  std::vector<double> g(m.x.size());
  const double U = model.evaluate(m.x, g).total;

  const energy::ContactPatches c = energy::contact_patches(m.sfs.x, axis, 0.02, 0);
  ASSERT_EQ(c.plus.size(), 13u);  // round(0.02 · 642)
  ASSERT_EQ(c.minus.size(), 13u);
  std::vector<int> side(m.x.size() / 3, 0);
  for (int v : c.plus) side[v] = 1;
  for (int v : c.minus) side[v] = -1;
  double along_plus = 0, along_minus = 0, net[3] = {0, 0, 0};
  for (std::size_t v = 0; v < side.size(); ++v) {
    const double expect = -side[v] * F / 13.0;  // ∂(−F S)/∂x_v = −F (±ê/13)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(g[3 * v + k], expect * axis[k], 1e-9 * F) << "vertex " << v;
      net[k] += g[3 * v + k];
    }
    const double p = m.x[3 * v] * axis[0] + m.x[3 * v + 1] * axis[1] + m.x[3 * v + 2] * axis[2];
    if (side[v] == 1) along_plus += p / 13;
    if (side[v] == -1) along_minus += p / 13;
  }
  for (double n : net) EXPECT_NEAR(n, 0, 1e-9 * F);  // no net force: no rigid drift
  EXPECT_NEAR(U, -F * (along_plus - along_minus), 1e-9 * std::abs(U));
}

TEST(Load, HasNoGaussNewtonCurvature) {
  test::PerturbedSfs m(3, 0.01);
  energy::Model model(m.sfs.mesh, m.sfs.x, load_only(50 * kPerPn), true);
  BlockCounter blocks;
  const energy::Model::RankOnes r = model.gauss_newton(m.x, blocks);
  EXPECT_EQ(blocks.blocks, 0);
  ASSERT_EQ(r.w.size(), 1u);
  EXPECT_EQ(r.w[0], 0.0);
}

TEST(Load, PassesFiniteDifferenceAndTaylorChecksBesideEveryTerm) {
  test::PerturbedSfs m(3, 0.01);
  energy::ModelParams p = test::all_terms(energy::TermForm::Nonlinear);
  p.set_law(Property::Load, LawKind::Linear);
  p.load_force = 50 * kPerPn;
  p.load_axis = {0.0, 0.6, 0.8};
  energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
  ASSERT_EQ(model.terms().back()->property(), Property::Load);
  for (int t = 0; t < static_cast<int>(model.terms().size()); ++t) {
    const energy::GradientCheck c = energy::check_gradient(model, m.x, t);
    SCOPED_TRACE(c.term);
    EXPECT_LT(c.fd_rel_error, 1e-6);
    EXPECT_TRUE(c.taylor_ok()) << "slope " << c.taylor_slope;
    EXPECT_EQ(c.linear, t + 1 == static_cast<int>(model.terms().size()));  // only the load is linear
  }
}

TEST(Load, PatchesByContactDiameterAndRefusals) {
  const mesh::Surface s = mesh::unit_icosphere(3);
  const energy::ContactPatches c = energy::contact_patches(s.x, {0, 0, 1}, 0.02, 0.5);
  ASSERT_FALSE(c.plus.empty());
  for (int v : c.plus) EXPECT_GT(s.x[3 * v + 2], std::cos(2 * std::asin(0.25)) - 1e-12);  // chord ≤ 0.25
  EXPECT_EQ(c.plus.size(), c.minus.size());  // the icosphere is symmetric under z → −z
  EXPECT_THROW(energy::contact_patches(s.x, {0, 0, 1}, 0.02, 3.0), InputError);  // patches meet
  EXPECT_THROW(energy::contact_patches(s.x, {0, 0, 1}, 1e-4, 0), InputError);    // no vertex
}

// Springs alone on a sphere of radius 3 µm; returns (E*, S, D_A) at the equilibrium under F.
struct Stretched {
  double energy, separation, axial;
};
Stretched stretch(const mesh::Surface& sphere, double F) {
  energy::ModelParams p = load_only(F);
  p.set_law(Property::Spring, LawKind::Barrier);
  energy::Model model(sphere.mesh, sphere.x, p, true);
  solver::Options o;
  o.gtol = 1e-7;
  const solver::Result r = solver::solve(model, sphere.x, o);
  EXPECT_TRUE(r.converged) << "F = " << F << ": " << r.stop_reason;
  const double U = model.evaluate(r.x).total;
  const double S = U - model.evaluate(r.x, {}, 0).total;  // the load's energy −F S, the only other term
  return {U, F > 0 ? -S / F : 0, analysis::stretch_diameters(r.x, {1, 0, 0}).axial};
}

TEST(Load, SpringSphereStretchesMonotonicallyAndObeysTheEnvelopeTheorem) {
  mesh::Surface sphere = mesh::unit_icosphere(2);
  for (double& c : sphere.x) c *= 3;
  double previous = analysis::stretch_diameters(sphere.x, {1, 0, 0}).axial;
  for (double pN : {10.0, 40.0, 100.0}) {
    const Stretched s = stretch(sphere, pN * kPerPn);
    EXPECT_GT(s.axial, previous + 0.05) << pN << " pN";
    previous = s.axial;
  }
  // dE*/dF = ∂U/∂F at the minimiser = −S(F): independent of the solver's path.
  const double F = 40 * kPerPn, h = 2 * kPerPn;
  const Stretched at = stretch(sphere, F), up = stretch(sphere, F + h), down = stretch(sphere, F - h);
  EXPECT_NEAR((up.energy - down.energy) / (2 * h), -at.separation, 2e-3 * at.separation);
}

}  // namespace

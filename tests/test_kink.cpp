// The DIAD kink: the subgradient residual of a state with hinges exactly at θ = 0, and the
// ϵ-continuation that turns a stalled minimisation into a converged one.
#include <gtest/gtest.h>

#include <cmath>

#include "config/scene.h"
#include "config/scene_mesh.h"
#include "solver/kink_continuation.h"
#include "support_meshes.h"

using namespace rbc;

namespace {

// A level-2 spheroid with a cap pressed flat (z clamped to 70 % of the top), rippled by 1e-9 µm:
// the hinges inside the cap have |θ| ~ 1e-9 rad (at the corner, with either sign), the rest are
// curved.
std::vector<double> flattened(const mesh::Surface& s) {
  std::vector<double> x = s.x;
  double top = 0;
  for (std::size_t v = 0; v < x.size(); v += 3) top = std::max(top, x[v + 2]);
  for (std::size_t v = 0; v < x.size(); v += 3)
    if (x[v + 2] > 0.7 * top) x[v + 2] = 0.7 * top + 1e-9 * static_cast<double>(v / 3 % 7) - 3e-9;
  return x;
}

TEST(Kink, SubgradientResidualIsTheSmoothedGradientWhereHingesSitAtTheCorner) {
  const test::PerturbedSfs m(2, 0);
  const std::vector<double> x = flattened(m.sfs);
  const energy::ModelParams exact = test::all_terms(energy::TermForm::Nonlinear);
  energy::Model model(m.sfs.mesh, m.sfs.x, exact, true);
  solver::Problem problem(model, x);
  constexpr double w = 1e-7;
  const solver::KinkStop k = solver::kink_residual(problem, x, w);
  ASSERT_GE(k.corner_hinges.size(), 20u) << "the flattened cap must put hinges at θ = 0";
  // Independent: the gradient of the model smoothed at the corner (width w: s_j = θ/w at the corner
  // hinges, as the residual chooses there, the exact sign θ elsewhere).
  energy::ModelParams p = exact;
  p.diad_corner = w;
  energy::Model smoothed(m.sfs.mesh, m.sfs.x, p, true);
  std::vector<double> gs(smoothed.dimension()), g0(model.dimension());
  smoothed.evaluate(x, gs);
  model.evaluate(x, g0);
  const double ref = solver::inf_norm(gs);
  EXPECT_NEAR(k.subgradient_residual, ref, 1e-6 * ref);
  // … and the exact gradient differs from it (the test has something to detect).
  double diff = 0;
  for (std::size_t i = 0; i < g0.size(); ++i) diff = std::max(diff, std::abs(g0[i] - gs[i]));
  EXPECT_GT(diff, 1e-3 * ref);
}

TEST(Kink, NoCornerHingesMeansTheResidualIsTheGradient) {
  const test::PerturbedSfs m(2, 0.01);
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(energy::TermForm::Nonlinear), true);
  solver::Problem problem(model, m.x);
  const solver::KinkStop k = solver::kink_residual(problem, m.x, 1e-6);
  std::vector<double> g(model.dimension());
  model.evaluate(m.x, g);
  EXPECT_TRUE(k.corner_hinges.empty());
  EXPECT_EQ(k.subgradient_residual, solver::inf_norm(g));
}

// Level 3 with ks = 6000 (Table III's stiff end): plain lbfgs stalls on the kink (the extremes
// matrix's first stalled case: 6003 evaluations, ‖∇U‖∞ = 28.8 ε/µm); the continuation converges.
TEST(Kink, StiffSkeletonStallsWithoutTheContinuationAndConvergesWithIt) {
  const auto s = config::default_scene({"mesh.level=3", "moduli.ks=6000"});
  const config::SceneMeshes m = config::build_meshes(s);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, true);
  solver::Options off = s.solver;
  off.kink_continuation = false;
  const solver::Result stalled = solver::solve(model, m.start, off);
  EXPECT_FALSE(stalled.converged);
  EXPECT_EQ(stalled.stop_reason, "stalled");
  const solver::Result r = solver::solve(model, m.start, s.solver);
  EXPECT_TRUE(r.converged) << r.stop_reason << ": " << r.message;
  EXPECT_TRUE(r.kink.used);
  EXPECT_LE(r.kink.subgradient_residual, s.solver.gtol);
  EXPECT_FALSE(r.kink.corner_hinges.empty());
  // The stalled state was already near the minimum in energy (4e-9 relative apart, measured): only
  // the stationarity test could not be met there.
  EXPECT_NEAR(r.energy, stalled.energy, 1e-6 * std::abs(stalled.energy));
}

}  // namespace

// The DIAD kink: the subgradient residual of a state with hinges exactly at θ = 0, and the
// ϵ-continuation that turns a stalled minimisation into a converged one.
#include <gtest/gtest.h>

#include <cmath>

#include "config/scene.h"
#include "config/scene_mesh.h"
#include "solver/kink_continuation.h"
#include "solver/split_hinges.h"
#include "support_meshes.h"

using namespace rbc;

namespace {

// A level-2 spheroid with a cap pressed flat (z clamped to 70 % of the top), rippled by `ripple`
// µm: with 1e-9 the hinges inside the cap have |θ| ~ 1e-9 rad (at the corner, with either sign),
// the rest are curved.
std::vector<double> flattened(const mesh::Surface& s, double ripple = 1e-9) {
  std::vector<double> x = s.x;
  double top = 0;
  for (std::size_t v = 0; v < x.size(); v += 3) top = std::max(top, x[v + 2]);
  for (std::size_t v = 0; v < x.size(); v += 3)
    if (x[v + 2] > 0.7 * top) x[v + 2] = 0.7 * top + ripple * (static_cast<double>(v / 3 % 7) - 3);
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

// The ℓ1 split of Ipopt's formulation (solver/split_hinges.h): made only where the DIAD term pushes
// ΔA′ down, and its change of ΔA′ and its constraint rows against central differences, on a cap
// rippled by 1e-5 µm (hinges there at |θ| ~ 1e-4 rad, away from the corner, where differences hold).
TEST(SplitHinges, MeasureChangeAndRowsMatchCentralDifferences) {
  const test::PerturbedSfs m(2, 0);
  std::vector<double> x = flattened(m.sfs, 1e-5);
  energy::ModelParams params = test::all_terms(energy::TermForm::Nonlinear);
  geometry::Geometry g(m.sfs.mesh);
  g.update(x, geometry::kAngles);
  const double D0 = params.D0;
  params.dA0_prime = 10;  // ΔA′ far below its target: U′ < 0, no split
  energy::Model up(m.sfs.mesh, m.sfs.x, params, true);
  EXPECT_EQ(solver::SplitHinges(solver::exact_diad(up), g, D0).size(), 0);
  params.dA0_prime = 0.01;  // far above: U′ > 0, every hinge split
  energy::Model model(m.sfs.mesh, m.sfs.x, params, true);
  const solver::SplitHinges split(solver::exact_diad(model), g, D0);
  ASSERT_EQ(split.size(), m.sfs.mesh.num_edges());
  const int H = split.size(), nx = static_cast<int>(x.size());
  std::vector<double> p(H), n(H);
  for (int k = 0; k < H; ++k) p[k] = 1e-3 * (k % 3), n[k] = 2e-3 * (k % 2);  // not a minimum: p·n ≠ 0
  std::vector<double> gx(nx, 0.0), dp(H), dn(H), rows(solver::SplitHinges::kRowEntries * H);
  split.measure_change_gradient(g, p.data(), n.data(), gx, dp.data(), dn.data());
  split.row_values(g, rows.data());
  std::vector<int> rr(rows.size()), cc(rows.size());
  split.row_pattern(m.sfs.mesh, 0, nx, nx + H, rr.data(), cc.data());
  std::vector<double> jac(static_cast<std::size_t>(H) * nx, 0.0);  // the rows' x part, dense
  for (std::size_t e = 0; e < rows.size(); ++e)
    if (cc[e] < nx) jac[static_cast<std::size_t>(rr[e]) * nx + cc[e]] += rows[e];
  constexpr double h = 1e-7;
  double worst_measure = 0, worst_row = 0, scale = 0;
  std::vector<double> ra(H), rb(H);
  for (int i = 0; i < nx; ++i) {
    std::vector<double> a = x, b = x;
    a[i] += h, b[i] -= h;
    g.update(a, geometry::kAngles);
    const double fa = split.measure_change(g, p.data(), n.data());
    split.row_residuals(g, p.data(), n.data(), ra.data());
    g.update(b, geometry::kAngles);
    const double fb = split.measure_change(g, p.data(), n.data());
    split.row_residuals(g, p.data(), n.data(), rb.data());
    worst_measure = std::max(worst_measure, std::abs((fa - fb) / (2 * h) - gx[i]));
    scale = std::max(scale, std::abs(gx[i]));
    for (int k = 0; k < H; ++k)
      worst_row = std::max(worst_row, std::abs((ra[k] - rb[k]) / (2 * h) - jac[static_cast<std::size_t>(k) * nx + i]));
  }
  EXPECT_GT(scale, 1e-4);
  EXPECT_LT(worst_measure, 1e-6 * scale);
  EXPECT_LT(worst_row, 1e-5);
  // p and n enter linearly: ∂/∂p_k = ∂/∂n_k = D0 l_j, and the rows' −1, +1.
  g.update(x, geometry::kAngles);
  for (int k = 0; k < H; ++k) {
    EXPECT_DOUBLE_EQ(dp[k], D0 * g.length(k));
    EXPECT_DOUBLE_EQ(dn[k], dp[k]);
    EXPECT_EQ(rows[solver::SplitHinges::kRowEntries * k + 12], -1.0);
    EXPECT_EQ(rows[solver::SplitHinges::kRowEntries * k + 13], 1.0);
  }
}

// Ipopt from the lbfgs equilibrium of the stiff-skeleton case (48 hinges at the corner): with the
// split it converges in a few iterations by the exact energy's subgradient rule; without it (the
// exact |θ| in ΔA′'s constraint) it does not within 30 iterations (measured before the split: 100
// iterations ended at ‖∇L‖∞ = 38 ε/µm, and 1000 drifted the cell by 5e4 µm).
TEST(Kink, IpoptConvergesAtTheKinkThroughTheSplitOnly) {
  const auto s = config::default_scene({"mesh.level=3", "moduli.ks=6000"});
  const config::SceneMeshes m = config::build_meshes(s);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, true);
  const solver::Result lbfgs = solver::solve(model, m.start, s.solver);
  ASSERT_TRUE(lbfgs.converged);
  ASSERT_FALSE(lbfgs.kink.corner_hinges.empty());
  solver::Options o = s.solver;
  o.method = solver::Method::Ipopt;
  o.ipopt_warm_start = false;
  o.ipopt_max_iterations = 30;
  const solver::Result r = solver::solve(model, lbfgs.x, o);
  EXPECT_TRUE(r.converged) << r.stop_reason << ": " << r.message;
  EXPECT_EQ(r.kink.method, "l1 split");
  EXPECT_LE(r.kink.subgradient_residual, o.gtol);
  EXPECT_FALSE(r.kink.corner_hinges.empty());
  EXPECT_LT(r.iterations, 30);
  o.kink_continuation = false;  // no split either
  const solver::Result exact = solver::solve(model, lbfgs.x, o);
  EXPECT_FALSE(exact.converged);
  EXPECT_FALSE(exact.kink.used);
}

}  // namespace

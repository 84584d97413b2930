// The stability certificate (solver/stability.h): Hessian-vector products, the lowest
// eigenvalues with the rigid modes removed, the verdict, the escape from a saddle.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "analysis/shape_measures.h"
#include "config/scene.h"
#include "config/scene_mesh.h"
#include "solver/hessian_product.h"
#include "solver/problem.h"
#include "solver/solver.h"
#include "solver/stability.h"
#include "support_dense_sink.h"
#include "support_meshes.h"

using namespace rbc;

namespace {

struct Equilibrium {
  std::unique_ptr<config::SceneMeshes> meshes;
  std::unique_ptr<energy::Model> model;
  solver::Options options;
  solver::Result r;
};

Equilibrium solved(const std::vector<std::string>& overrides) {
  const auto s = config::default_scene(overrides);
  Equilibrium e;
  e.meshes = std::make_unique<config::SceneMeshes>(config::build_meshes(s));
  e.model = std::make_unique<energy::Model>(e.meshes->reference.mesh, e.meshes->reference.x, s.model, true);
  e.options = s.solver;
  e.r = solver::solve(*e.model, e.meshes->start, e.options);
  return e;
}

double asphericity(const Equilibrium& e) {
  return analysis::asphericity(e.r.x);
}

// Solved far below the default stop (gtol 1e-9), so that the rotations are zero modes to the
// precision asked: H r = ω × ∇U vanishes only with ∇U.
TEST(Stability, LowestEigenvaluesMatchADenseFiniteDifferenceHessian) {
  for (const char* form : {"nonlinear", "classic"}) {
    SCOPED_TRACE(form);
    Equilibrium e = solved({"mesh.level=2", std::string("model.form=") + form, "solver.gtol=1e-9"});
    ASSERT_TRUE(e.r.converged) << e.r.stop_reason;
    solver::StabilityOptions so;
    so.modes = 10;
    so.guards = 3;
    so.residual_tolerance = 1e-5;
    const solver::Stability s = solver::certify(*e.model, e.r, e.options, so);
    ASSERT_TRUE(s.converged);
    EXPECT_EQ(s.rigid_modes_removed, 6);

    solver::Problem problem(*e.model, e.r.x);
    solver::HessianProduct H(problem, e.r.x, ~0u, {});
    const std::vector<double> dense = solver::dense_hessian(H);
    const int n = static_cast<int>(e.r.x.size());
    const Eigen::Map<const Eigen::MatrixXd> M(dense.data(), n, n);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> all(M);
    const double lmax = all.eigenvalues().cwiseAbs().maxCoeff();
    // Before projection: the six smallest |λ| are the rigid modes, at |λ| < 1e-8 λ_max, and only six.
    std::vector<double> by_size(all.eigenvalues().data(), all.eigenvalues().data() + n);
    std::sort(by_size.begin(), by_size.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
    for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(by_size[i]), 1e-8 * lmax) << i;
    EXPECT_GT(std::abs(by_size[6]), 1e-5 * lmax);
    // After: the dense eigenvalues of P H P on the rigid modes' complement, against LOBPCG's.
    const Eigen::MatrixXd C = solver::rigid_modes(e.r.x);
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n) - C * C.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> projected(Q * M * Q);
    std::vector<double> rest;
    for (int i = 0; i < n; ++i)
      if (std::abs(projected.eigenvalues()[i]) > 1e-8 * lmax) rest.push_back(projected.eigenvalues()[i]);
    ASSERT_EQ(static_cast<int>(rest.size()), n - 6);
    for (int i = 0; i < so.modes; ++i) EXPECT_NEAR(s.lowest[i], rest[i], 1e-6 * std::abs(rest[i])) << i;
    EXPECT_EQ(s.verdict, "minimum");  // measured: λ_min 20.6 (nonlinear), 25.0 (classic) ε/µm²
    // An independent route to the same curvature, through the energy alone (no gradient): its
    // second difference along the softest mode m, (U(x + tm) − 2U(x) + U(x − tm)) / t² |m|².
    const Eigen::Map<const Eigen::VectorXd> m(s.softest_mode.data(), n);
    const double t = 3e-4;
    std::vector<double> xp = e.r.x, xm = e.r.x;
    for (int i = 0; i < n; ++i) xp[i] += t * m[i], xm[i] -= t * m[i];
    const double second =
        (e.model->evaluate(xp).total - 2 * e.model->evaluate(e.r.x).total + e.model->evaluate(xm).total) /
        (t * t * m.squaredNorm());
    EXPECT_NEAR(second, s.lowest[0], 1e-4 * s.lowest[0]);  // at t = 1e-3: 1.6e-4 apart, the O(t²) error
    EXPECT_GT(s.lowest[0], 100 * s.tolerance);
  }
}

// The products against an exact Hessian: the vertex bending's Gauss–Newton blocks plus its
// curvature (test_fluid.cpp checks those against differences of the gradient entry by entry).
TEST(Stability, HessianProductsMatchTheExactVertexBendingHessian) {
  energy::ModelParams p = test::only(energy::Property::Bending, energy::LawKind::Quadratic);
  p.bending_discretisation = energy::BendingDiscretisation::Vertex;
  const test::PerturbedSfs m(1, 0.02, 9);
  energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
  const int n = model.dimension();
  test::DenseSink exact(n);
  model.gauss_newton(m.x, exact);
  model.curvature(m.x, exact);
  solver::Problem problem(model, m.x);
  solver::HessianProduct H(problem, m.x, ~0u, {});
  const std::vector<double> fd = solver::dense_hessian(H);
  double scale = 0, worst = 0;
  for (int k = 0; k < n * n; ++k) {
    scale = std::max(scale, std::abs(exact.H[k]));
    worst = std::max(worst, std::abs(exact.H[k] - fd[k]));
  }
  EXPECT_LT(worst / scale, 1e-7);  // measured 1.2e-10
  std::printf("largest entry %.4g, largest difference %.3g (relative %.2g)\n", scale, worst, worst / scale);
}

// A state held by symmetry: a sphere of springs and bending squeezed by the volume penalty to
// reduced volume 0.6 keeps its icosahedral symmetry under lbfgs (asphericity ~1e-27) and stops
// on the symmetric stationary point, past its buckling: a saddle. The escape buckles it into a
// dented shell of lower energy, a minimum.
TEST(Stability, SqueezedSphereIsASaddleAndTheEscapeBucklesIt) {
  std::vector<std::string> scene = {"mesh.source=\"sphere\"",     "mesh.level=2",           "mesh.radius=3",
                                    "targets.A0=113.1",           "model.form=\"classic\"", "terms.local_area=\"off\"",
                                    "terms.total_area=\"off\"",   "terms.ddad=\"off\"",     "terms.diad=\"off\"",
                                    "targets.reduced_volume=0.6", "start.perturb=0",        "solver.gtol=1e-7",
                                    "solver.stability=\"on\""};
  scene.push_back("solver.escape_saddles=false");
  const Equilibrium held = solved(scene);
  ASSERT_TRUE(held.r.converged);
  EXPECT_LT(asphericity(held), 1e-12);
  EXPECT_EQ(held.r.stability.verdict, "saddle");
  EXPECT_LT(held.r.stability.lowest[0], -10.0);  // measured −59.0 ε/µm²
  EXPECT_TRUE(held.r.escapes.empty());

  scene.back() = "solver.escape_saddles=true";
  const Equilibrium escaped = solved(scene);
  ASSERT_TRUE(escaped.r.converged);
  EXPECT_EQ(escaped.r.stability.verdict, "minimum");
  ASSERT_EQ(escaped.r.escapes.size(), 1u);
  const solver::Escape& e = escaped.r.escapes[0];
  EXPECT_NEAR(e.eigenvalue, held.r.stability.lowest[0], 1e-3 * std::abs(e.eigenvalue));
  EXPECT_NEAR(e.energy_before, held.r.energy, 1e-6 * held.r.energy);
  EXPECT_LT(e.energy_after, 0.9 * e.energy_before);  // measured 6761 → 4960 ε
  EXPECT_DOUBLE_EQ(escaped.r.energy, e.energy_after);
  EXPECT_GT(asphericity(escaped), 0.01);  // measured 0.077
  // Every evaluation counted: the first solve, the line search along ±m (a few), the second solve.
  EXPECT_GT(escaped.r.evaluations, held.r.evaluations + e.evaluations);
  EXPECT_LT(escaped.r.evaluations, held.r.evaluations + e.evaluations + 30);
}

// Ipopt holds A and V: its certificate is the Lagrangian's Hessian on their tangent space, which
// at the same equilibrium agrees with the penalty form's lowest eigenvalues (the penalties only
// stiffen the directions along ∇A and ∇V, which the tangent space leaves out).
TEST(Stability, ConstrainedEquilibriumIsCertifiedOnTheTangentSpace) {
  const Equilibrium penalty = solved({"mesh.level=3", "solver.gtol=1e-6", "solver.stability=\"on\""});
  const Equilibrium held =
      solved({"mesh.level=3", "solver.gtol=1e-6", "solver.stability=\"on\"", "solver.method=\"ipopt\""});
  ASSERT_TRUE(penalty.r.converged && held.r.converged);
  ASSERT_TRUE(held.r.constrained);
  EXPECT_EQ(held.r.stability.held, (std::vector<std::string>{"total_area", "volume"}));
  EXPECT_TRUE(penalty.r.stability.held.empty());
  EXPECT_EQ(held.r.stability.verdict, "minimum");
  EXPECT_EQ(penalty.r.stability.verdict, "minimum");
  std::printf("lowest: penalty %.6g %.6g, held %.6g %.6g\n", penalty.r.stability.lowest[0],
              penalty.r.stability.lowest[1], held.r.stability.lowest[0], held.r.stability.lowest[1]);
  EXPECT_NEAR(held.r.stability.lowest[0], penalty.r.stability.lowest[0],
              0.02 * penalty.r.stability.lowest[0]);  // measured 5.108 and 5.145
}

// A saddle of the constrained (Ipopt) problem, from the extremes matrix (level 3, classic,
// kad = 1.8e5): the step along its softest mode is taken on the constraint set (A and V restored
// after the step, else the penalty energy rises on both sides and no escape is tried), and the
// re-minimised state is lower, certified a minimum, and still holds A and V.
TEST(Stability, ConstrainedSaddleIsLeftOnTheConstraintSet) {
  std::vector<std::string> scene = {"mesh.level=3",
                                    "model.form=\"classic\"",
                                    "moduli.kad=180000",
                                    "solver.method=\"ipopt\"",
                                    "solver.stability=\"on\"",
                                    "solver.escape_saddles=false"};
  const Equilibrium held = solved(scene);
  ASSERT_TRUE(held.r.converged && held.r.constrained);
  EXPECT_EQ(held.r.stability.verdict, "saddle");
  EXPECT_LT(held.r.stability.lowest[0], -0.1);  // measured −0.274 ε/µm²

  scene.back() = "solver.escape_saddles=true";
  const Equilibrium escaped = solved(scene);
  ASSERT_TRUE(escaped.r.converged);
  ASSERT_FALSE(escaped.r.escapes.empty());
  const solver::Escape& e = escaped.r.escapes[0];
  EXPECT_NE(e.step, 0.0);
  EXPECT_LT(e.energy_after, e.energy_before - 0.1);  // measured 4280.53 → 4279.26 ε
  EXPECT_EQ(escaped.r.stability.verdict, "minimum");
  const energy::ModelParams& p = escaped.model->params();
  solver::Problem problem(*escaped.model, escaped.r.x);
  EXPECT_NEAR(problem.measure_value(problem.global_measure(energy::Property::TotalArea), escaped.r.x), p.A0,
              1e-8 * p.A0);
  EXPECT_NEAR(problem.measure_value(problem.global_measure(energy::Property::Volume), escaped.r.x), p.V0, 1e-8 * p.V0);
}

// An Ipopt equilibrium with hinges at the exact |θ|'s corner (extremes matrix, level 3, ks = 6000):
// they are held flat, their pull enters as fitted multipliers and the corner is smoothed inside
// the products, which are then linear. Before, a held hinge's θ crossed zero at second order
// along some directions and not others: LOBPCG stopped unconverged after 300 iterations with a
// tolerance of 2 % of λ₁ (undecided).
TEST(Stability, CornerHingesHeldFlatGiveAConvergedCertificate) {
  const Equilibrium e = solved({"mesh.level=3", "moduli.ks=6000", "solver.method=\"ipopt\"", "solver.stability=\"on\"",
                                "solver.escape_saddles=false"});
  ASSERT_TRUE(e.r.converged);
  const solver::Stability& s = e.r.stability;
  EXPECT_GT(s.corner_hinges, 10);  // measured 56
  EXPECT_GT(s.corner_smoothing, 0.0);
  EXPECT_TRUE(s.converged);
  EXPECT_LT(s.iterations, 100);  // measured 16
  EXPECT_EQ(s.verdict, "minimum");
  EXPECT_LT(s.tolerance, 1e-3 * s.lowest[0]);  // measured 7e-4 against λ₁ = 11.05 ε/µm²
}

}  // namespace

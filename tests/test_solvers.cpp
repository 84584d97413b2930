// Solvers on small meshes (seconds): agreement, monotone descent, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analysis/shape_measures.h"
#include "analysis/stretch_measures.h"
#include "config/scene.h"
#include "config/scene_mesh.h"
#include "mesh/shapes.h"
#include "solver/preconditioner.h"
#include "solver/rebuild_rule.h"
#include "solver/solver.h"

using namespace rbc;

namespace {

struct Solved {
  solver::Result r;
  analysis::ShapeMeasures m;
};

Solved solve(const std::vector<std::string>& overrides, solver::Method method) {
  const auto s = config::default_scene(overrides);
  static std::vector<std::unique_ptr<config::SceneMeshes>> keep;  // the model refers to the mesh
  keep.push_back(std::make_unique<config::SceneMeshes>(config::build_meshes(s)));
  const auto& m = *keep.back();
  energy::Model model(m.reference.mesh, m.reference.x, s.model, true);
  solver::Options o = s.solver;  // the scene's options, as `rbcshape run` uses them
  o.method = method;
  Solved out{solver::solve(model, m.start, o), {}};
  geometry::Geometry g(m.reference.mesh);
  g.update(out.r.x, geometry::kAngles | geometry::kVolume);
  out.m = analysis::measure_shape(g, s.model.D0, s.model.diad_smoothing);
  return out;
}

const std::vector<std::string> kSmallDiscocyte = {"mesh.level=3"};

// Two runs ended in the same equilibrium: A, V, ΔA and ΔA′ within 1e-3, the diameter within 2e-3
// (the model's minima are nearly degenerate, so observables, not energies, must agree).
void expect_same_observables(const Solved& a, const Solved& b) {
  for (auto [x, y] : {std::pair{a.m.area, b.m.area},
                      {a.m.volume, b.m.volume},
                      {a.m.delta_a, b.m.delta_a},
                      {a.m.delta_a_prime, b.m.delta_a_prime}})
    EXPECT_NEAR(y / x, 1, 1e-3);
  EXPECT_NEAR(b.m.diameter / a.m.diameter, 1, 2e-3);
}

// No accepted iterate raised the energy (beyond rounding).
void expect_energy_never_rises(const solver::Result& r) {
  for (std::size_t i = 1; i < r.history.size(); ++i)
    EXPECT_LE(r.history[i].energy, r.history[i - 1].energy * (1 + 1e-12)) << "iteration " << i;
}

TEST(Solvers, PreconditionedLbfgsFindsTheSymmetricBiconcaveDiscocyte) {
  const Solved s = solve(kSmallDiscocyte, solver::Method::Lbfgs);
  EXPECT_TRUE(s.r.converged) << s.r.stop_reason;
  EXPECT_LE(s.r.gnorm_inf, 3e-4);
  EXPECT_LT(s.r.evaluations, 300);
  EXPECT_NEAR(s.m.area, 140, 0.7);
  EXPECT_NEAR(s.m.volume, 93.48, 0.94);
  EXPECT_NEAR(s.m.delta_a, 0.172, 0.02 * 0.172);
  EXPECT_NEAR(s.m.delta_a_prime, 0.254, 0.02 * 0.254);
  EXPECT_GT(s.m.dimple_top, 0.3);  // both faces concave
  EXPECT_GT(s.m.dimple_bottom, 0.3);
  EXPECT_LT(s.m.mirror_asymmetry, 0.02);
  EXPECT_LT(s.r.worst_limit_fraction, 0.98);
}

TEST(Preconditioner, InverseIsSymmetricPositiveDefiniteInEveryKind) {
  const auto s = config::default_scene(kSmallDiscocyte);
  const auto m = config::build_meshes(s);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, true);
  solver::Problem problem(model, m.start);
  for (auto kind :
       {solver::PreconditionerKind::Vertex, solver::PreconditionerKind::Hinge, solver::PreconditionerKind::Full}) {
    solver::Preconditioner P(problem, 1.0, kind);
    ASSERT_TRUE(P.rebuild(m.start));
    std::vector<double> a(model.dimension()), b(model.dimension()), pa, pb;
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::sin(1.3 * i), b[i] = std::cos(0.7 * i);
    P.apply(a, pa);
    P.apply(b, pb);
    double apb = 0, bpa = 0, apa = 0;
    for (std::size_t i = 0; i < a.size(); ++i) apb += a[i] * pb[i], bpa += b[i] * pa[i], apa += a[i] * pa[i];
    EXPECT_NEAR(apb, bpa, 1e-10 * std::abs(apb));
    EXPECT_GT(apa, 0);
  }
}

// The rebuild rule: due every precondition_every iterations; skipped while no vertex has moved
// precondition_move mean edge lengths since the last rebuild, but at most twice in a row.
TEST(Preconditioner, ADueRebuildWaitsForAMoveButNotMoreThanTwice) {
  const auto s = config::default_scene(kSmallDiscocyte);
  const auto m = config::build_meshes(s);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, true);
  solver::Problem problem(model, m.start);
  solver::Preconditioner P(problem, 1.0);
  ASSERT_TRUE(P.rebuild(m.start));
  solver::Options o;
  o.precondition_every = 5;
  o.precondition_move = 0.1;
  const double l = 1.0;  // µm: the rule's length scale, so one vertex moved by 0.2 is past it
  solver::RebuildRule rule(o, l, P.kind());
  std::vector<double> x = m.start;
  EXPECT_FALSE(rule.due(0, P, x));
  EXPECT_FALSE(rule.due(3, P, x));   // not a multiple of 5
  EXPECT_FALSE(rule.due(5, P, x));   // unmoved: skipped once
  x[3 * 7 + 1] += 0.09;              // within the distance
  EXPECT_FALSE(rule.due(10, P, x));  // skipped twice
  EXPECT_TRUE(rule.due(15, P, x));   // the third due one in a row is kept
  ASSERT_TRUE(P.rebuild(x));
  EXPECT_FALSE(rule.due(20, P, x));
  x[3 * 11 + 2] -= 0.2;  // one vertex past the distance from the new build point
  EXPECT_TRUE(rule.due(25, P, x));
  ASSERT_TRUE(P.rebuild(x));
  // A distance of 0: every due iteration at which anything moved (the rule before the option).
  o.precondition_move = 0;
  solver::RebuildRule every(o, l, P.kind());
  x[0] += 1e-12;
  EXPECT_TRUE(every.due(5, P, x));
  // Auto (negative): 0.1 with the hinge preconditioner, every due rebuild with the others; a
  // distance given is taken whatever the kind.
  o.precondition_move = -1;
  EXPECT_EQ(solver::RebuildRule::move(o, solver::PreconditionerKind::Hinge), 0.1);
  EXPECT_EQ(solver::RebuildRule::move(o, solver::PreconditionerKind::Vertex), 0.0);
  EXPECT_EQ(solver::RebuildRule::move(o, solver::PreconditionerKind::Full), 0.0);
  o.precondition_move = 0.3;
  EXPECT_EQ(solver::RebuildRule::move(o, solver::PreconditionerKind::Vertex), 0.3);
}

// Auto takes the vertex preconditioner below kHingeFromVertices vertices and the hinge one from
// there; a kind named is kept at any size.
TEST(Preconditioner, AutoTakesTheHingeKindFromTwentyThousandVertices) {
  using solver::PreconditionerKind;
  EXPECT_EQ(solver::kHingeFromVertices, 20000);
  EXPECT_EQ(solver::resolve(PreconditionerKind::Auto, 10242), PreconditionerKind::Vertex);
  EXPECT_EQ(solver::resolve(PreconditionerKind::Auto, 19999), PreconditionerKind::Vertex);
  EXPECT_EQ(solver::resolve(PreconditionerKind::Auto, 20000), PreconditionerKind::Hinge);
  EXPECT_EQ(solver::resolve(PreconditionerKind::Auto, 40962), PreconditionerKind::Hinge);
  EXPECT_EQ(solver::resolve(PreconditionerKind::Vertex, 40962), PreconditionerKind::Vertex);
  EXPECT_EQ(solver::resolve(PreconditionerKind::Hinge, 642), PreconditionerKind::Hinge);
  EXPECT_EQ(solver::resolve(PreconditionerKind::Full, 40962), PreconditionerKind::Full);
}

// The line searches check the limits only when an evaluation reports an element on its law's
// continuation (past the switch at 0.98 of a limit): the flag must be set whenever an element is
// past a limit. Checked with the limit nearest reached at 0.97, 0.99 and 1.01 of it in two ways:
// one vertex pulled outwards (its springs and triangles: the element terms) and the whole SFS
// stretched (the global area term first).
TEST(Solvers, EvaluationsFlagElementsOnTheirContinuation) {
  const auto s = config::default_scene(kSmallDiscocyte);
  const auto m = config::build_meshes(s);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, true);
  solver::Problem problem(model, m.start);
  std::vector<double> g;
  EXPECT_FALSE(model.evaluate(m.reference.x, g).continued);
  const std::vector<double>& x0 = m.reference.x;
  auto pulled = [&](double t) {  // vertex 0 moved by t along its position vector
    std::vector<double> x = x0;
    for (int k = 0; k < 3; ++k) x[k] *= 1 + t;
    return x;
  };
  auto stretched = [&](double t) {
    std::vector<double> x = x0;
    for (double& v : x) v *= 1 + t;
    return x;
  };
  for (const auto& move :
       {std::function<std::vector<double>(double)>(pulled), std::function<std::vector<double>(double)>(stretched)})
    for (double target : {0.97, 0.99, 1.01}) {
      double lo = 0, hi = 2;  // the worst limit fraction grows with t
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (problem.worst_limit(move(mid)).fraction < target ? lo : hi) = mid;
      }
      const std::vector<double> x = move(0.5 * (lo + hi));
      ASSERT_NEAR(problem.worst_limit(x).fraction, target, 1e-6);
      const energy::Evaluation e = model.evaluate(x, g);
      EXPECT_TRUE(std::isfinite(e.total)) << target;  // the continued laws stay finite past a limit
      EXPECT_EQ(e.continued, target > 0.98) << target << " " << problem.worst_limit(x).term;
    }
}

TEST(Solvers, EnergyNeverIncreasesAlongAcceptedIterates) {
  const Solved s = solve(kSmallDiscocyte, solver::Method::Lbfgs);
  ASSERT_GT(s.r.history.size(), 10u);
  expect_energy_never_rises(s.r);
}

TEST(Solvers, NloptAndIpoptAgreeWithLbfgsOnTheSmallDiscocyte) {
  const Solved a = solve(kSmallDiscocyte, solver::Method::Lbfgs);
  // Ipopt holds A = A0 and V = V0 exactly: a slightly different equilibrium, same ADE state.
  const Solved b = solve(kSmallDiscocyte, solver::Method::Nlopt);
  EXPECT_TRUE(b.r.converged) << b.r.stop_reason << " " << b.r.message;
  expect_same_observables(a, b);
  const Solved c = solve(kSmallDiscocyte, solver::Method::Ipopt);
  EXPECT_TRUE(c.r.converged) << c.r.stop_reason << " " << c.r.message;
  EXPECT_NEAR(c.m.area, 140, 1e-7);
  EXPECT_NEAR(c.m.volume, 93.48, 1e-7);
  EXPECT_NEAR(c.m.delta_a / a.m.delta_a, 1, 2e-3);
  EXPECT_NEAR(c.m.delta_a_prime / a.m.delta_a_prime, 1, 2e-3);
  EXPECT_NEAR(c.m.diameter / a.m.diameter, 1, 2e-3);
}

// Truncated Newton–CG reaches the same discocyte (one of its nearly degenerate neighbours: its
// observables, not its energy, must agree), never raising the energy, and says what it cost.
TEST(Solvers, NewtonCgAgreesWithLbfgsOnTheSmallDiscocyte) {
  const Solved a = solve(kSmallDiscocyte, solver::Method::Lbfgs);
  const Solved n = solve(kSmallDiscocyte, solver::Method::Newton);
  EXPECT_TRUE(n.r.converged) << n.r.stop_reason << " " << n.r.message;
  EXPECT_LE(n.r.gnorm_inf, 3e-4);
  expect_same_observables(a, n);
  EXPECT_LT(n.m.mirror_asymmetry, 0.02);
  EXPECT_LT(n.r.worst_limit_fraction, 0.98);
  EXPECT_NE(n.r.message.find("Hessian–vector products"), std::string::npos) << n.r.message;
  ASSERT_GT(n.r.history.size(), 5u);
  expect_energy_never_rises(n.r);
}

TEST(Solvers, NewtonCgOutOfBudgetSaysSo) {
  const Solved n = solve({"mesh.level=3", "solver.max_evaluations=50"}, solver::Method::Newton);
  EXPECT_FALSE(n.r.converged);
  EXPECT_EQ(n.r.stop_reason, "max_evaluations");
  EXPECT_GT(n.r.gnorm_inf, 3e-4);
}

TEST(Solvers, VerletFromTheStressFreeShapeAgreesWithLbfgs) {
  // The paper's dynamics (m = 1, μ = 49.14, Δt = 2e-3) on the level-3 mesh. With coefficients
  // not matched to the mesh (model.element_sizes = "given") a spring is pinned at its barrier
  // instead (cli.verlet_stuck_at_limit).
  const Solved a = solve(kSmallDiscocyte, solver::Method::Lbfgs);
  const Solved v = solve({"mesh.level=3", "solver.max_evaluations=100000"}, solver::Method::Verlet);
  EXPECT_TRUE(v.r.converged) << v.r.stop_reason << " " << v.r.message;
  expect_same_observables(a, v);
  EXPECT_NEAR(v.m.asphericity_gyration / a.m.asphericity_gyration, 1, 1e-3);
  EXPECT_NEAR(v.r.energy / a.r.energy, 1, 3e-3);
}

TEST(Solvers, IpoptPastItsMemoryBoundStopsAndSaysSo) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer aborts on a failed allocation instead of returning null";
#endif
  // 1 MB of growth is far less than MUMPS's workspace for the level-3 discocyte (1926 variables):
  // its allocation fails, and the run must end unconverged, naming the bound, on a finite state.
  // Cold: from a warm start that already meets the stopping rule, a failed Ipopt changes nothing.
  std::vector<std::string> tight = kSmallDiscocyte;
  tight.push_back("solver.ipopt_memory=0.001");
  tight.push_back("solver.ipopt_warm_start=false");
  const Solved s = solve(tight, solver::Method::Ipopt);
  EXPECT_FALSE(s.r.converged);
  EXPECT_EQ(s.r.stop_reason, "memory_bound") << s.r.message;
  EXPECT_NE(s.r.message.find("within the bound of"), std::string::npos) << s.r.message;
  EXPECT_NE(s.r.message.find("solver.ipopt_memory"), std::string::npos) << s.r.message;
  for (double v : s.r.x) ASSERT_TRUE(std::isfinite(v));
  // The process's own limit is back where it was: the same scene then converges.
  const Solved again = solve(kSmallDiscocyte, solver::Method::Ipopt);
  EXPECT_TRUE(again.r.converged) << again.r.stop_reason << " " << again.r.message;
}

TEST(Solvers, AllFourStretchTheSmallDiscocyteAlike) {
  // The load enters every solver's evaluations: the level-3 discocyte pulled with 30 pN along x.
  // At the default gtol (3e-4) NLopt's line search ends at its rounding floor, and whether it gets
  // there first is a coin toss: with history lengths 5, 8, 10, 12, 15 and 20 it stalled
  // (1.6× short) in 3 of 6 runs, a different 3 for the roundings of two builds (2026-12-24). At
  // 1e-3 it converged in all 8 runs tried; the diameters agree as well at either gtol.
  const std::vector<std::string> pulled = {"mesh.level=3", "load.force=\"30 pN\"", "model.diad_smoothing=1e-3",
                                           "solver.max_evaluations=200000", "solver.gtol=1e-3"};
  const auto s = config::default_scene(pulled);
  const solver::Method methods[] = {solver::Method::Lbfgs, solver::Method::Nlopt, solver::Method::Ipopt,
                                    solver::Method::Verlet};
  std::vector<double> axial;
  for (solver::Method method : methods) {
    const Solved r = solve(pulled, method);
    EXPECT_TRUE(r.r.converged) << solver::method_name(method) << ": " << r.r.stop_reason << " " << r.r.message;
    axial.push_back(analysis::stretch_diameters(r.r.x, s.model.load_axis).axial);
  }
  EXPECT_GT(axial[0], 12.0);  // unloaded: 8.2 µm
  for (std::size_t k = 1; k < axial.size(); ++k)
    EXPECT_NEAR(axial[k] / axial[0], 1, 5e-3) << solver::method_name(methods[k]);
}

// The hinge preconditioner (auto's choice from 20 000 vertices), asked for at level 4: the same
// discocyte as the vertex one, in fewer evaluations (131 against 148; at level 3 it takes more,
// 129 against 117: what it keeps matters more on finer meshes), and each run's result names the
// preconditioner it used (auto resolved).
TEST(Solvers, TheHingePreconditionerReachesTheVertexOnesDiscocyte) {
  const std::vector<std::string> level4 = {"mesh.level=4"};
  const Solved vertex = solve(level4, solver::Method::Lbfgs);
  std::vector<std::string> hinge_scene = level4;
  hinge_scene.push_back("solver.preconditioner=\"hinge\"");
  const Solved hinge = solve(hinge_scene, solver::Method::Lbfgs);
  ASSERT_TRUE(vertex.r.converged) << vertex.r.stop_reason;
  ASSERT_TRUE(hinge.r.converged) << hinge.r.stop_reason << " " << hinge.r.message;
  EXPECT_EQ(vertex.r.preconditioner, solver::PreconditionerKind::Vertex);
  EXPECT_EQ(hinge.r.preconditioner, solver::PreconditionerKind::Hinge);
  expect_same_observables(vertex, hinge);
  EXPECT_LT(hinge.r.evaluations, vertex.r.evaluations);
  expect_energy_never_rises(hinge.r);
}

TEST(Solvers, LbfgsFromASphereReachesTheSameDiscocyte) {
  // A start far from the stress-free reference approaches its targets in stages (solver/target_staging.h); without
  // them the exact sphere buckles along the wrong axis and stalls in a sheared disc.
  const Solved a = solve(kSmallDiscocyte, solver::Method::Lbfgs);
  const Solved s = solve({"mesh.level=3", "start.shape=sphere"}, solver::Method::Lbfgs);
  EXPECT_TRUE(s.r.converged) << s.r.stop_reason << " " << s.r.message;
  EXPECT_NE(s.r.message.find("stages"), std::string::npos) << s.r.message;
  EXPECT_NEAR(s.r.energy / a.r.energy, 1, 3e-3);
  EXPECT_NEAR(s.m.delta_a_prime / a.m.delta_a_prime, 1, 2e-3);
  EXPECT_GT(s.m.dimple_top, 0.3);
  EXPECT_GT(s.m.dimple_bottom, 0.3);
  EXPECT_LT(s.m.mirror_asymmetry, 0.02);
  // Without stages (and without the kink continuation) the sphere lands in the sheared-disc trap
  // (U = 8071 ε, an E I by the classifier) and stalls there on the |θ| kink.
  const Solved off =
      solve({"mesh.level=3", "start.shape=sphere", "solver.target_stages=0", "solver.kink_continuation=false"},
            solver::Method::Lbfgs);
  EXPECT_FALSE(off.r.converged);
  EXPECT_GT(off.r.energy / a.r.energy, 1.5);
  // The corner continuation alone leaves the trap too (measured: 5084 evaluations, U within 3e-4 of
  // the discocyte's); the stages stay the default: they avoid the trap instead of leaving it.
  const Solved kink = solve({"mesh.level=3", "start.shape=sphere", "solver.target_stages=0"}, solver::Method::Lbfgs);
  EXPECT_TRUE(kink.r.converged) << kink.r.stop_reason << " " << kink.r.message;
  EXPECT_NEAR(kink.r.energy / a.r.energy, 1, 3e-3);
}

// Sphere of area 140 µm² as reference and start, V0 = 0.8 of its volume. DIAD smoothed: from a
// sphere ΔA′ > ΔA0′ and the exact |θ| pins edges (docs/model.md §6).
const std::vector<std::string> kVesicle08 = {"mesh.source=sphere",       "mesh.level=3",
                                             "targets.V0=124.61",        "targets.dA0=0.1678",
                                             "targets.dA0_prime=0.1678", "model.diad_smoothing=1e-2",
                                             "start.perturb=0.002"};

TEST(Solvers, AllFourAgreeOnASphereDeflatedToVPointEight) {
  const Solved a = solve(kVesicle08, solver::Method::Lbfgs), b = solve(kVesicle08, solver::Method::Nlopt);
  EXPECT_TRUE(a.r.converged) << a.r.stop_reason;
  EXPECT_TRUE(b.r.converged) << b.r.stop_reason;
  EXPECT_NEAR(a.m.reduced_volume, 0.8, 0.01);
  EXPECT_NEAR(b.r.energy / a.r.energy, 1, 1e-5);
  EXPECT_NEAR(b.m.asphericity_gyration / a.m.asphericity_gyration, 1, 1e-3);
  // Ipopt holds A and V exactly (with the constraints' own curvature in its Hessian).
  const Solved c = solve(kVesicle08, solver::Method::Ipopt);
  EXPECT_TRUE(c.r.converged) << c.r.stop_reason << " " << c.r.message;
  EXPECT_NEAR(c.m.area, 140, 1e-7);
  EXPECT_NEAR(c.m.volume, 124.61, 1e-7);
  // V held exactly where the penalty leaves it 0.03 % high: a slightly different equilibrium, and
  // this soft vesicle's asphericity moves fast with v (measured: 4.5 % apart, ΔA 0.16 %).
  EXPECT_NEAR(c.m.asphericity_gyration / a.m.asphericity_gyration, 1, 0.08);
  EXPECT_NEAR(c.m.delta_a / a.m.delta_a, 1, 5e-3);
  // The dynamics from a sphere needs more than 1000 τ on this soft vesicle (solver/README.md), so
  // it starts from the perturbed L-BFGS minimum and must come back to rest there.
  const auto s = config::default_scene(kVesicle08);
  const auto m = config::build_meshes(s);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, true);
  std::vector<double> x = a.r.x;
  mesh::perturb(x, 0.005, 9);
  solver::Options o;
  o.method = solver::Method::Verlet;
  o.max_evaluations = 60000;
  const solver::Result r = solver::solve(model, x, o);
  EXPECT_TRUE(r.converged) << r.stop_reason << " " << r.message;
  geometry::Geometry g(m.reference.mesh);
  g.update(r.x, geometry::kAngles | geometry::kVolume);
  const auto v = analysis::measure_shape(g, s.model.D0, s.model.diad_smoothing);
  EXPECT_NEAR(v.volume / a.m.volume, 1, 1e-3);
  EXPECT_NEAR(v.delta_a_prime / a.m.delta_a_prime, 1, 2e-3);
  EXPECT_NEAR(v.asphericity_gyration / a.m.asphericity_gyration, 1, 1e-2);
}

// The solvers' dot product sums in four interleaved partial sums (solver.h): element i goes to sum
// i mod 4, the tail to sum 0, and the sums are added as (s0 + s1) + (s2 + s3). Its SIMD form must
// give exactly that, at every length and at an address that is not 16-byte aligned.
TEST(Solvers, DotProductIsTheFourPartialSumsBitForBit) {
  std::vector<double> a(40), b(40);
  for (int i = 0; i < 40; ++i) a[i] = std::sin(1.7 * i + 0.3) * std::pow(10.0, i % 7 - 3), b[i] = std::cos(0.9 * i);
  for (int offset = 0; offset < 2; ++offset)
    for (std::size_t n = 0; n + offset <= a.size(); ++n) {
      const double *x = a.data() + offset, *y = b.data() + offset;
      double s[4] = {0, 0, 0, 0};
      const std::size_t body = n / 4 * 4;
      for (std::size_t i = 0; i < body; ++i) s[i % 4] += x[i] * y[i];
      for (std::size_t i = body; i < n; ++i) s[0] += x[i] * y[i];
      EXPECT_EQ(rbc::solver::dot(x, y, n), (s[0] + s[1]) + (s[2] + s[3])) << "n = " << n << ", offset " << offset;
    }
}

}  // namespace

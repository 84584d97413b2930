// Fluid membranes: the vertex (Jülicher) bending term, the mesh regularisation (equiangulation,
// tangential vertex averaging, the normal frame) and a vesicle solved to convergence.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/shape_measures.h"
#include "energy/gradient_check.h"
#include "energy/measures.h"
#include "mesh/equiangulation.h"
#include "mesh/mesh_quality.h"
#include "mesh/tangential_relaxation.h"
#include "solver/problem.h"
#include "solver/regularisation.h"
#include "solver/solver.h"
#include "support_dense_sink.h"
#include "support_meshes.h"

using namespace rbc;

namespace {

energy::ModelParams vertex_bending(double m0 = 0) {
  energy::ModelParams p = test::only(energy::Property::Bending, energy::LawKind::Quadratic);
  p.bending_discretisation = energy::BendingDiscretisation::Vertex;
  p.m0 = m0;
  return p;
}

// Helfrich's vesicle of A0 = 140 µm² at reduced volume v: bending on vertices, A and V, nothing else.
energy::ModelParams vesicle(double v) {
  energy::ModelParams p;
  for (const auto& i : energy::properties()) p.set_law(i.property, energy::LawKind::Off);
  for (energy::Property q : {energy::Property::Bending, energy::Property::TotalArea, energy::Property::Volume})
    p.set_law(q, energy::LawKind::Quadratic);
  p.bending_discretisation = energy::BendingDiscretisation::Vertex;
  const double R0 = std::sqrt(140 / (4 * M_PI));
  p.V0 = v * 4 * M_PI / 3 * R0 * R0 * R0;
  return p;
}

// ψ_v = (2M_v − c0 A_v)/√A_v of one vertex, written out here from its definition (M_v = ¼ Σ l θ
// over the vertex's edges, A_v = ⅓ Σ a over its faces), independently of vertex_bending.cpp.
double psi(const mesh::TriMesh& mesh, const std::vector<double>& x, int v, double c0) {
  geometry::Geometry g(mesh);
  g.update(x, geometry::kAngles);
  double M = 0, A = 0;
  for (int j = 0; j < mesh.num_edges(); ++j)
    if (mesh.edges()[j].v1 == v || mesh.edges()[j].v2 == v) M += 0.25 * g.length(j) * g.angle(j);
  for (int t = 0; t < mesh.num_faces(); ++t)
    for (int w : mesh.faces()[t])
      if (w == v) A += g.area(t) / 3;
  return (2 * M - c0 * A) / std::sqrt(A);
}

TEST(VertexBending, GradientMatchesFiniteDifferencesAndTaylor) {
  for (double m0 : {0.0, 0.7}) {
    SCOPED_TRACE("m0 " + std::to_string(m0));
    const test::PerturbedSfs m(3, 0.01, 5);
    energy::Model model(m.sfs.mesh, m.sfs.x, vertex_bending(m0), true);
    ASSERT_EQ(model.terms().size(), 1u);
    const energy::GradientCheck c = energy::check_gradient(model, m.x, 0);
    EXPECT_LT(c.fd_rel_error, 1e-6);
    EXPECT_NEAR(c.taylor_slope, 2.0, 0.1);
  }
}

// The energy is Σ (κ/2) ψ_v² with ψ_v as written in this file: checked value for value.
TEST(VertexBending, EnergyIsTheSumOverVerticesOfTheHelfrichDensity) {
  const test::PerturbedSfs m(1, 0.02, 3);
  const double m0 = 0.4;
  energy::Model model(m.sfs.mesh, m.sfs.x, vertex_bending(m0), true);
  double expected = 0;
  for (int v = 0; v < m.sfs.mesh.num_vertices(); ++v) expected += 0.5 * 48 * std::pow(psi(m.sfs.mesh, m.x, v, m0), 2);
  EXPECT_NEAR(model.evaluate(m.x).total, expected, 1e-10 * expected);
}

// GN = Σ_v κ ∇ψ_v∇ψ_vᵀ with ∇ψ_v from central differences of ψ_v above.
TEST(VertexBending, GaussNewtonBlocksAreTheOuterProductsOfTheVertexMeasureGradients) {
  const test::PerturbedSfs m(1, 0.02, 9);
  const double m0 = 0.3, kappa = 48, h = 1e-6;
  energy::Model model(m.sfs.mesh, m.sfs.x, vertex_bending(m0), true);
  const int n = model.dimension();
  test::DenseSink sink(n);
  const auto ones = model.gauss_newton(m.x, sink);
  EXPECT_TRUE(ones.u.empty());
  std::vector<double> expected(sink.H.size(), 0.0);
  for (int v = 0; v < m.sfs.mesh.num_vertices(); ++v) {
    std::vector<double> u(n), x = m.x;
    for (int i = 0; i < n; ++i) {
      const double x0 = x[i];
      x[i] = x0 + h;
      const double up = psi(m.sfs.mesh, x, v, m0);
      x[i] = x0 - h;
      u[i] = (up - psi(m.sfs.mesh, x, v, m0)) / (2 * h);
      x[i] = x0;
    }
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) expected[a * n + b] += kappa * u[a] * u[b];
  }
  double scale = 0, worst = 0;
  for (std::size_t k = 0; k < expected.size(); ++k)
    scale = std::max(scale, std::abs(expected[k])), worst = std::max(worst, std::abs(sink.H[k] - expected[k]));
  EXPECT_LT(worst / scale, 1e-6);
}

// Gauss–Newton plus curvature is the whole Hessian: against central differences of the analytic
// gradient (an independent route: no second derivative of θ, l or a is used), on a perturbed
// level-1 mesh, with and without spontaneous curvature; the curvature part is not small there.
TEST(VertexBending, GaussNewtonPlusCurvatureIsTheHessian) {
  for (double m0 : {0.0, 0.6}) {
    SCOPED_TRACE("m0 " + std::to_string(m0));
    const test::PerturbedSfs m(1, 0.02, 9);
    energy::Model model(m.sfs.mesh, m.sfs.x, vertex_bending(m0), true);
    const int n = model.dimension();
    test::DenseSink gn(n), full(n);
    model.gauss_newton(m.x, gn);
    model.gauss_newton(m.x, full);
    model.curvature(m.x, full);
    std::vector<double> xp = m.x, xm = m.x, gp(n), gm(n);
    const double h = 1e-6;
    double scale = 0, worst = 0, curvature = 0;
    for (int i = 0; i < n; ++i) {
      xp[i] += h, xm[i] -= h;
      model.evaluate(xp, gp), model.evaluate(xm, gm);
      xp[i] = xm[i] = m.x[i];
      for (int r = 0; r < n; ++r) {
        const double fd = (gp[r] - gm[r]) / (2 * h), k = static_cast<std::size_t>(r) * n + i;
        scale = std::max(scale, std::abs(fd));
        worst = std::max(worst, std::abs(full.H[k] - fd));
        curvature = std::max(curvature, std::abs(full.H[k] - gn.H[k]));
      }
    }
    EXPECT_LT(worst / scale, 1e-7);      // measured 3e-10 and 2e-10
    EXPECT_GT(curvature / scale, 0.05);  // measured 0.16 and 0.15: a missing curvature would fail
  }
}

// Sphere of radius R: (κ/2)(2/R − c0)² 4πR², reached at second order (tools/studies/sphere_convergence:
// +1.90e-3, +4.76e-4, +1.19e-4, +2.98e-5 at levels 3–6 for c0 = 0), whatever R.
TEST(VertexBending, SphereConvergesToHelfrichAtSecondOrder) {
  double previous = 0;
  for (int level = 3; level <= 6; ++level) {
    for (double R : {1.0, 3.0}) {
      for (double c0 : {0.0, 0.25}) {
        const mesh::Surface s = mesh::ellipsoid(level, R, R, R);
        energy::Model model(s.mesh, s.x, vertex_bending(c0), false);
        const double exact = 0.5 * 48 * std::pow(2 / R - c0, 2) * 4 * M_PI * R * R;
        const double error = model.evaluate(s.x).total / exact - 1;
        SCOPED_TRACE("level " + std::to_string(level) + " R " + std::to_string(R) + " c0 " + std::to_string(c0));
        EXPECT_GT(error, 0);
        EXPECT_LT(error, 0.15 / std::pow(4.0, level - 1));  // level 3: 1.9e-3 (c0 = 0.25: 6.2e-3) < 9.4e-3
        if (R == 3.0 && c0 == 0.0) {
          if (level > 3) {
            EXPECT_NEAR(previous / error, 4.0, 0.05);
          }
          previous = error;
        }
      }
    }
  }
}

TEST(VertexBending, OnlyTheClassicLawIsAccepted) {
  energy::ModelParams p = vertex_bending();
  p.set_law(energy::Property::Bending, energy::LawKind::Barrier);
  bool named = false;
  for (const energy::ParamIssue& i : energy::validate(p)) named |= i.key == "terms.bending";
  EXPECT_TRUE(named);
}

// Every edge of the result meets the Delaunay criterion, the mesh is still closed and oriented
// (TriMesh checks on construction), its smallest angle did not fall and the mean smallest angle rose.
TEST(Equiangulation, FlipsABadTriangulationBackToDelaunay) {
  mesh::Surface s = mesh::ellipsoid(3, 2, 2, 2);
  std::vector<mesh::Face> faces = s.mesh.faces();
  // Spoil the triangulation: stretch the sphere into a long ellipsoid, whose icosphere edges
  // are then far from Delaunay.
  for (std::size_t i = 0; i < s.x.size(); i += 3) s.x[i] *= 4;
  auto angle = [&](int p, int a, int b) {
    double u[3], v[3];
    for (int i = 0; i < 3; ++i) u[i] = s.x[3 * a + i] - s.x[3 * p + i], v[i] = s.x[3 * b + i] - s.x[3 * p + i];
    const double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    return std::acos(dot /
                     std::sqrt((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])));
  };
  auto mean_smallest_angle = [&](const std::vector<mesh::Face>& fs) {
    double sum = 0;
    for (const mesh::Face& f : fs)
      sum += std::min({angle(f[0], f[1], f[2]), angle(f[1], f[2], f[0]), angle(f[2], f[0], f[1])});
    return sum / fs.size();
  };
  const double before = mesh::mesh_quality(s.mesh, s.x).min_angle, mean_before = mean_smallest_angle(faces);
  const int flips = mesh::equiangulate(s.mesh.num_vertices(), faces, s.x);
  EXPECT_GT(flips, 0);
  const mesh::TriMesh flipped(s.mesh.num_vertices(), faces);
  EXPECT_EQ(flipped.euler_characteristic(), 2);
  EXPECT_GE(mesh::mesh_quality(flipped, s.x).min_angle, before);
  EXPECT_GT(mean_smallest_angle(faces), mean_before + 0.05);
  for (const mesh::Edge& e : flipped.edges()) EXPECT_LE(angle(e.w3, e.v1, e.v2) + angle(e.w4, e.v1, e.v2), M_PI + 1e-9);
  EXPECT_EQ(mesh::equiangulate(s.mesh.num_vertices(), faces, s.x), 0);  // nothing left to flip
}

// One sweep moves every vertex within its tangent plane (the area-weighted normal before the
// sweep) and evens out a tangentially jittered sphere.
TEST(TangentialRelaxation, MovesAlongTheSurfaceOnlyAndEvensTheTriangles) {
  mesh::Surface s = mesh::ellipsoid(3, 2, 2, 2);
  std::vector<double> x = s.x;
  mesh::perturb(x, 0.05, 7);
  for (std::size_t i = 0; i < x.size(); i += 3) {  // back onto the sphere: a tangential jitter
    const double r = std::hypot(x[i], x[i + 1], x[i + 2]);
    for (int k = 0; k < 3; ++k) x[i + k] *= 2 / r;
  }
  const std::vector<double> before = x, normals = mesh::vertex_normals(s.mesh, x);
  mesh::relax_tangentially(s.mesh, x, 1);
  double worst = 0, moved = 0;
  for (std::size_t i = 0; i < x.size(); i += 3) {
    double along = 0, len = 0;
    for (int k = 0; k < 3; ++k)
      along += (x[i + k] - before[i + k]) * normals[i + k], len += std::pow(x[i + k] - before[i + k], 2);
    worst = std::max(worst, std::abs(along)), moved = std::max(moved, std::sqrt(len));
  }
  EXPECT_GT(moved, 1e-3);
  EXPECT_LT(worst, 1e-12);
  mesh::relax_tangentially(s.mesh, x, 4);
  EXPECT_GT(mesh::mesh_quality(s.mesh, x).min_angle, mesh::mesh_quality(s.mesh, before).min_angle + 5);
}

// Under a normal frame the problem's gradient is n (n·∇U) per vertex, and project() maps onto it.
TEST(NormalFrame, GradientAndStepsAreTheNormalComponents) {
  const test::PerturbedSfs m(2, 0.01);
  energy::Model model(m.sfs.mesh, m.sfs.x, vertex_bending(), true);
  std::vector<double> full(model.dimension()), g;
  model.evaluate(m.x, full);
  solver::Problem problem(model, m.x);
  const std::vector<double> n = mesh::vertex_normals(m.sfs.mesh, m.x);
  problem.set_normal_frame(n);
  problem.evaluate(m.x, g);
  for (std::size_t i = 0; i < g.size(); i += 3) {
    const double c = n[i] * full[i] + n[i + 1] * full[i + 1] + n[i + 2] * full[i + 2];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(g[i + k], c * n[i + k], 1e-12 * (1 + std::abs(c)));
  }
  std::vector<double> d = full;
  problem.project(d);
  EXPECT_EQ(d, g);
}

// The rigid motions as a normal frame makes them (n_v (n_v·r(x_v)) per vertex) are held: six on a
// triaxial shape, five on a spheroid (its rotation about the axis of symmetry is tangential), and
// project() leaves nothing of a vector along them or across the normals.
TEST(NormalFrame, HeldRigidModesAreOrthonormalNormalFieldsThatProjectRemoves) {
  for (const double axis : {1.0, 1.3}) {  // the oblate spheroid, then stretched along x: triaxial
    const test::PerturbedSfs m(2, 1e-4);
    std::vector<double> x = m.x;
    for (std::size_t i = 0; i < x.size(); i += 3) x[i] *= axis;
    energy::Model model(m.sfs.mesh, x, vertex_bending(), true);
    solver::Problem problem(model, x);
    const std::vector<double> n = mesh::vertex_normals(m.sfs.mesh, x);
    problem.set_normal_frame(n);
    problem.hold_rigid_modes(x);
    const auto& q = problem.held_modes();
    ASSERT_EQ(q.size(), axis == 1.0 ? 5u : 6u);
    for (std::size_t a = 0; a < q.size(); ++a) {
      for (std::size_t i = 0; i < x.size(); i += 3) {  // normal at every vertex
        const double c = n[i] * q[a][i] + n[i + 1] * q[a][i + 1] + n[i + 2] * q[a][i + 2];
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[a][i + k], c * n[i + k], 1e-14);
      }
      for (std::size_t b = 0; b <= a; ++b) {
        double d = 0;
        for (std::size_t i = 0; i < x.size(); ++i) d += q[a][i] * q[b][i];
        EXPECT_NEAR(d, a == b ? 1.0 : 0.0, 1e-12);
      }
    }
    std::vector<double> full(model.dimension());
    model.evaluate(x, full);
    std::vector<double> v = full;
    problem.project(v);
    for (const auto& mode : q) {
      double d = 0;
      for (std::size_t i = 0; i < x.size(); ++i) d += mode[i] * v[i];
      EXPECT_NEAR(d, 0, 1e-12 * solver::inf_norm(full));
    }
    std::vector<double> twice = v;
    problem.project(twice);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(twice[i], v[i], 1e-12 * solver::inf_norm(full));
    // held_part is what project() took away beyond the normal projection.
    std::vector<double> normal = full;
    for (std::size_t i = 0; i < x.size(); i += 3) {
      const double c = n[i] * full[i] + n[i + 1] * full[i + 1] + n[i + 2] * full[i + 2];
      for (int k = 0; k < 3; ++k) normal[i + k] = c * n[i + k];
    }
    double removed = 0;
    for (std::size_t i = 0; i < x.size(); ++i) removed = std::max(removed, std::abs(normal[i] - v[i]));
    EXPECT_GT(removed, 0);
    EXPECT_NEAR(problem.held_part(full), removed, 1e-12 * solver::inf_norm(full));
  }
}

// The oblate vesicle at v = 0.6 from the stress-free spheroid (level 4): lbfgs converges to the
// centred discocyte and meets the stop rule in the normals where it ends, not only in those where
// its last cycle began. Before the rigid modes were held its cycles sheared the mesh (the cell
// translated by 18 µm over 100 cycles, vertices crowded into the rim, triangles collapsed) or ended
// on an off-centre state (D 9.9 µm); before the frame was renewed after a converged cycle, one
// cycle converged on the start spheroid's normals with 0.03 ε/µm along its own. Surface Evolver
// gives D = 8.277 µm for the same vesicle at level 5 (docs/results/vesicles.md).
TEST(Vesicle, OblateConvergesToTheCentredDiscocyteInItsOwnNormals) {
  const mesh::Surface s = mesh::stress_free_spheroid(4, 140, 0.94);
  const energy::ModelParams p = vesicle(0.6);
  energy::Model model(s.mesh, s.x, p, true);
  const solver::Options o;
  const solver::Result r = solver::solve(model, s.x, o);
  ASSERT_TRUE(r.converged) << r.stop_reason << " " << r.message;
  const mesh::TriMesh end(s.mesh.num_vertices(), r.faces.empty() ? s.mesh.faces() : r.faces);
  energy::Model at_end(end, r.x, p, true);
  solver::Problem problem(at_end, r.x);
  problem.set_normal_frame(mesh::vertex_normals(end, r.x));
  problem.hold_rigid_modes(r.x);
  std::vector<double> g;
  problem.evaluate(r.x, g);
  EXPECT_LE(solver::inf_norm(g), o.gtol);
  EXPECT_LE(r.regularisation.held_residual, o.gtol);
  geometry::Geometry geo(end);
  geo.update(r.x, geometry::kAngles | geometry::kVolume);
  EXPECT_NEAR(analysis::measure_shape(geo, p.D0, 0).diameter, 8.277, 0.05);
}

// A vesicle without skeleton (bending on vertices, A and V) converges by the default stop at
// level 4, from the stress-free spheroid, with every angle at or above 20°, and says what the
// regulariser did.
TEST(Vesicle, ConvergesWithRegularisedMesh) {
  const mesh::Surface s = mesh::stress_free_spheroid(4, 140, 0.94);
  const energy::ModelParams p = vesicle(0.9);
  energy::Model model(s.mesh, s.x, p, true);
  solver::Options o;
  ASSERT_TRUE(solver::regularise(model, o));
  const solver::Result r = solver::solve(model, s.x, o);
  EXPECT_TRUE(r.converged) << r.stop_reason << " " << r.message;
  EXPECT_LE(r.gnorm_inf, o.gtol);
  EXPECT_TRUE(r.regularisation.used);
  EXPECT_GE(r.regularisation.cycles, 1);
  const mesh::TriMesh end(s.mesh.num_vertices(), r.faces.empty() ? s.mesh.faces() : r.faces);
  EXPECT_GE(mesh::mesh_quality(end, r.x).min_angle, solver::kMinAngle);
  EXPECT_NEAR(r.regularisation.min_angle_end, mesh::mesh_quality(end, r.x).min_angle, 1e-12);
}

}  // namespace

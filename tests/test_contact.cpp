// Self-avoidance: the point–triangle and segment–segment distances, the contact term's gradient, its Gauss–Newton
// blocks and its pair search, each against a route that does not use the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "energy/contact.h"
#include "energy/gradient_check.h"
#include "geometry/point_triangle.h"
#include "geometry/segment_segment.h"
#include "mesh/cgal_tools.h"
#include "solver/problem.h"
#include "solver/solver.h"
#include "support_dense_sink.h"
#include "support_meshes.h"

using namespace rbc;

namespace {

// Two sheets 0.1 µm apart: an oblate ellipsoid 2 µm across, flattened to 0.05 µm half-thickness.
struct Flat {
  mesh::Surface s = mesh::ellipsoid(2, 1.0, 1.0, 0.05);
  std::vector<double> x;
  Flat() : x(s.x) { mesh::perturb(x, 0.005, 7); }
};

constexpr double kRange = 0.2;

energy::ModelParams contact_only() {
  energy::ModelParams p = test::only(energy::Property::Contact, energy::LawKind::Barrier);
  p.kc = 2, p.contact_range = kRange;
  return p;
}

// The vertices within two edges of v, from the edge list.
std::set<int> two_ring(const mesh::TriMesh& m, int v) {
  std::set<int> one = {v};
  for (const mesh::Edge& e : m.edges())
    if (e.v1 == v || e.v2 == v) one.insert(e.v1 == v ? e.v2 : e.v1);
  std::set<int> two = one;
  for (const mesh::Edge& e : m.edges())
    if (one.count(e.v1) || one.count(e.v2)) two.insert(e.v1), two.insert(e.v2);
  return two;
}

double distance(const double* p, const double* a, const double* b, const double* c) {
  const geometry::Nearest n = geometry::nearest_point(p, a, b, c);
  return std::hypot(p[0] - n.q[0], p[1] - n.q[1], p[2] - n.q[2]);
}

double segment_distance(const double* p0, const double* p1, const double* q0, const double* q1) {
  const geometry::SegmentNearest n = geometry::nearest_points(p0, p1, q0, q1);
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += std::pow(p0[k] + n.s * (p1[k] - p0[k]) - q0[k] - n.t * (q1[k] - q0[k]), 2);
  return std::sqrt(d2);
}

}  // namespace

// Against the smallest distance over a fine grid of (s, t): never farther than a sample, and within
// the grid's spacing of the best one; parallel and crossing segments included.
TEST(NearestSegmentPoints, AreTheClosestPointsOfTheSegments) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    double p0[3], p1[3], q0[3], q1[3];
    for (int k = 0; k < 3; ++k) p0[k] = u(rng), p1[k] = u(rng), q0[k] = u(rng), q1[k] = u(rng);
    if (trial % 4 == 0)  // parallel: q1 − q0 along p1 − p0
      for (int k = 0; k < 3; ++k) q1[k] = q0[k] + 0.7 * (p1[k] - p0[k]);
    const geometry::SegmentNearest n = geometry::nearest_points(p0, p1, q0, q1);
    EXPECT_GE(n.s, 0);
    EXPECT_LE(n.s, 1);
    EXPECT_GE(n.t, 0);
    EXPECT_LE(n.t, 1);
    double best = INFINITY;
    const int steps = 400;
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; j <= steps; ++j) {
        const double s = static_cast<double>(i) / steps, t = static_cast<double>(j) / steps;
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += std::pow(p0[k] + s * (p1[k] - p0[k]) - q0[k] - t * (q1[k] - q0[k]), 2);
        best = std::min(best, std::sqrt(d2));
      }
    const double d = segment_distance(p0, p1, q0, q1);
    EXPECT_LE(d, best + 1e-12) << "trial " << trial;
    EXPECT_GT(d, best - 1e-2);
  }
  const double a[3] = {-1, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, -1, 0.3}, d[3] = {0, 1, 0.3};
  const geometry::SegmentNearest cross = geometry::nearest_points(a, b, c, d);
  EXPECT_NEAR(cross.s, 0.5, 1e-15);
  EXPECT_NEAR(cross.t, 0.5, 1e-15);
  EXPECT_NEAR(segment_distance(a, b, c, d), 0.3, 1e-15);
}

// Against the smallest distance over a fine grid of barycentric points (a brute-force route): the
// region logic gives the nearest point to within the grid's spacing, never farther than a sample.
TEST(NearestPoint, IsTheClosestPointOfTheTriangle) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const double a[3] = {0, 0, 0}, b[3] = {1, 0.1, 0}, c[3] = {0.3, 0.9, 0.2};
  for (int trial = 0; trial < 200; ++trial) {
    const double p[3] = {u(rng), u(rng), u(rng)};
    const geometry::Nearest n = geometry::nearest_point(p, a, b, c);
    EXPECT_NEAR(n.beta[0] + n.beta[1] + n.beta[2], 1.0, 1e-12);
    for (double w : n.beta) EXPECT_GE(w, -1e-12);
    double best = INFINITY;
    const int steps = 300;
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; i + j <= steps; ++j) {
        const double wb = static_cast<double>(i) / steps, wc = static_cast<double>(j) / steps, wa = 1 - wb - wc;
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += std::pow(p[k] - (wa * a[k] + wb * b[k] + wc * c[k]), 2);
        best = std::min(best, std::sqrt(d2));
      }
    const double d = distance(p, a, b, c);
    EXPECT_LE(d, best + 1e-12);
    EXPECT_GT(d, best - 5e-3);  // the grid's spacing is ~1/300 of an edge
  }
}

TEST(Contact, GradientMatchesFiniteDifferencesAndTaylor) {
  const Flat f;
  energy::Model model(f.s.mesh, f.x, contact_only(), true);
  ASSERT_EQ(model.terms().size(), 1u);
  const auto& term = dynamic_cast<const energy::Contact&>(*model.terms()[0]);
  model.evaluate(f.x);
  EXPECT_GT(term.pairs_in_range(model.geometry()), 100);
  const energy::GradientCheck c = energy::check_gradient(model, f.x, 0);
  // The check's 5-point stencil (step ~5e-5 µm) is off by 1.5e-3 here, from curvature, not from the
  // gradient: between two nearly parallel edges of the two sheets the nearest points slide fast as
  // the edges turn, and where one reaches an end d is C¹ only. Central differences with steps of
  // 1e-6 µm agree to ~1e-8 (1e-4 µm: 3e-3, 1e-5: 2e-7), and the Taylor remainder falls as h².
  // A wrong gradient term is off by O(1).
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> g(f.x.size());
  model.evaluate(f.x, g);
  for (int direction = 0; direction < 3; ++direction) {
    std::vector<double> up = f.x, down = f.x;
    double slope = 0;
    const double h = 1e-6;
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      const double d = u(rng);
      up[i] += h * d, down[i] -= h * d, slope += g[i] * d;
    }
    const double fd = (model.evaluate(up).total - model.evaluate(down).total) / (2 * h);
    EXPECT_NEAR(fd, slope, 1e-6 * std::abs(slope)) << "direction " << direction;
  }
  EXPECT_NEAR(c.taylor_slope, 2.0, 0.1);
}

// The pairs the cell search finds are exactly the brute-force pairs (every vertex against every
// face none of whose vertices is within two edges, every edge against every edge whose ends are
// more than two edges from its own), and the energy is their sum of kc φ(d/δ); the
// Gauss–Newton blocks are 4 kc φ″/δ² ∇_a d ∇_a dᵀ on each pair's vertices, with ∇d by central
// differences of the distance.
TEST(Contact, PairsEnergyAndGaussNewtonAgreeWithBruteForce) {
  const Flat f;
  const energy::ModelParams p = contact_only();
  energy::Model model(f.s.mesh, f.x, p, true);
  const mesh::TriMesh& m = f.s.mesh;
  const int n = model.dimension();
  std::vector<double> expected(static_cast<std::size_t>(n) * n, 0.0);
  double energy = 0, nearest = kRange;
  // One pair's share of the energy and the blocks, if in range; distance_of(y) is its d at y.
  auto expect_pair = [&](const int(&ids)[4], auto distance_of) {
    std::vector<double> y = f.x;
    const double d = distance_of(y);
    if (d >= kRange) return false;
    nearest = std::min(nearest, d);
    const double s = d / kRange;
    energy += p.kc * std::pow(1 - s, 3) / s;
    const double w = 4 * p.kc * (2 / (s * s * s) - 2) / (kRange * kRange);
    for (int a = 0; a < 4; ++a) {
      double g[3];
      for (int k = 0; k < 3; ++k) {
        const double keep = y[3 * ids[a] + k], h = 1e-7;
        y[3 * ids[a] + k] = keep + h;
        const double up = distance_of(y);
        y[3 * ids[a] + k] = keep - h;
        g[k] = (up - distance_of(y)) / (2 * h);
        y[3 * ids[a] + k] = keep;
      }
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          expected[static_cast<std::size_t>(3 * ids[a] + r) * n + 3 * ids[a] + c] += w * g[r] * g[c];
    }
    return true;
  };
  int pairs = 0, edge_pairs = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const std::set<int> near = two_ring(m, v);
    for (const mesh::Face& t : m.faces()) {
      if (near.count(t[0]) || near.count(t[1]) || near.count(t[2])) continue;
      const int ids[4] = {v, t[0], t[1], t[2]};
      pairs += expect_pair(ids, [&](const std::vector<double>& y) {
        return distance(&y[3 * v], &y[3 * t[0]], &y[3 * t[1]], &y[3 * t[2]]);
      });
    }
  }
  // Edge–edge pairs: every pair of edges whose four ends are more than two edges apart.
  const auto& edges = m.edges();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::set<int> r1 = two_ring(m, edges[i].v1), r2 = two_ring(m, edges[i].v2);
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      const int ids[4] = {edges[i].v1, edges[i].v2, edges[j].v1, edges[j].v2};
      if (r1.count(ids[2]) || r1.count(ids[3]) || r2.count(ids[2]) || r2.count(ids[3])) continue;
      edge_pairs += expect_pair(ids, [&](const std::vector<double>& y) {
        return segment_distance(&y[3 * ids[0]], &y[3 * ids[1]], &y[3 * ids[2]], &y[3 * ids[3]]);
      });
    }
  }
  ASSERT_GT(pairs, 100);
  ASSERT_GT(edge_pairs, 100);
  pairs += edge_pairs;
  const energy::Evaluation e = model.evaluate(f.x);
  EXPECT_NEAR(e.total, energy, 1e-10 * energy);
  const auto& term = dynamic_cast<const energy::Contact&>(*model.terms()[0]);
  EXPECT_EQ(term.pairs_in_range(model.geometry()), pairs);
  EXPECT_NEAR(term.step_bound(model.geometry()), 0.45 * nearest, 1e-15);  // from the evaluation at f.x
  model.evaluate(f.s.x);  // elsewhere: the bound at f.x is then searched for again
  geometry::Geometry at(m);
  at.update(f.x, geometry::kCoordinates);
  EXPECT_NEAR(term.step_bound(at), 0.45 * nearest, 1e-15);
  // The solvers' longest step along d: the bound over d's largest vertex displacement.
  std::vector<double> d(f.x.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::sin(0.3 * static_cast<double>(i));
  solver::Problem problem(model, f.x);
  EXPECT_NEAR(problem.longest_step(f.x, d), 0.45 * nearest / solver::largest_displacement(d), 1e-13);
  test::DenseSink sink(n);
  model.gauss_newton(f.x, sink);
  double scale = 0, worst = 0;
  for (std::size_t k = 0; k < expected.size(); ++k)
    scale = std::max(scale, std::abs(expected[k])), worst = std::max(worst, std::abs(sink.H[k] - expected[k]));
  EXPECT_LT(worst / scale, 1e-6);
}

// Off by default, and then not in the model at all: an absent term costs nothing.
TEST(Contact, IsOffUnlessNamedAndThenAbsent) {
  const energy::ModelParams p;
  EXPECT_FALSE(p.on(energy::Property::Contact));
  const test::PerturbedSfs m(2, 0.0);
  energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
  for (const auto& t : model.terms()) EXPECT_NE(t->property(), energy::Property::Contact);
}

// On a smooth closed surface nothing is in range: the two-ring exclusion keeps a sheet from
// repelling itself, so switching the term on changes neither energy nor gradient of the SFS.
TEST(Contact, ASmoothSurfaceIsOutOfRange) {
  const test::PerturbedSfs m(3, 0.0);
  energy::ModelParams p = contact_only();
  p.contact_range = 0;  // half the mean edge
  energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
  model.evaluate(m.x);
  EXPECT_EQ(dynamic_cast<const energy::Contact&>(*model.terms()[0]).pairs_in_range(model.geometry()), 0);
  EXPECT_EQ(model.evaluate(m.x).total, 0.0);
}

TEST(Contact, NonPositiveStrengthIsRefusedByKey) {
  energy::ModelParams p = contact_only();
  p.kc = 0;
  bool named = false;
  for (const energy::ParamIssue& i : energy::validate(p)) named |= i.key == "moduli.kc";
  EXPECT_TRUE(named);
}

// Two sheets 0.3 µm apart squeezed together (a volume target of 1e-3 µm³ under a stiff penalty;
// springs hold the mesh) for 300 evaluations: they come into range and stop short of each other,
// with no crossing face pair. Without the step bound the barrier alone let S III's invagination
// through its wall (docs/model.md §14), and here (the bound switched off by hand: 296 crossings).
TEST(Contact, SqueezedSheetsDoNotPassThroughEachOther) {
  const mesh::Surface s = mesh::ellipsoid(3, 1.0, 1.0, 0.15);
  energy::ModelParams p = contact_only();
  for (energy::Property q : {energy::Property::Spring, energy::Property::Bending, energy::Property::Volume})
    p.set_law(q, energy::LawKind::Quadratic);  // springs hold the mesh; the volume penalty squeezes
  p.kb = 1, p.V0 = 1e-3, p.kv = 1e3, p.contact_range = 0.1;
  energy::Model model(s.mesh, s.x, p, true);
  solver::Options o;
  o.max_evaluations = 300;
  const solver::Result r = solver::solve(model, s.x, o);
  EXPECT_LT(model.evaluate(r.x).total, model.evaluate(s.x).total);
  EXPECT_EQ(mesh::count_self_intersections(s.mesh, r.x), 0);
  model.evaluate(r.x);
  const auto& term = dynamic_cast<const energy::Contact&>(*model.terms().back());  // in Property order
  EXPECT_GT(term.pairs_in_range(model.geometry()), 10);                            // the sheets were pushed into range
  EXPECT_GT(term.step_bound(model.geometry()), 0);
}

// Without self-avoidance no term bounds a step: the longest step is +inf, and the model does not
// even bring its geometry to the point asked about.
TEST(Contact, WithoutItNoStepIsBoundedAndTheGeometryIsNotTouched) {
  const test::PerturbedSfs m(2, 0.01);
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(energy::TermForm::Nonlinear), true);
  solver::Problem problem(model, m.x);
  std::vector<double> y = m.x, d(m.x.size(), 1.0);
  y[0] += 0.1;
  EXPECT_EQ(problem.longest_step(y, d), INFINITY);
  EXPECT_FALSE(model.geometry().current_at(y, geometry::kCoordinates));
}

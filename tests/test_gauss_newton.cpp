// The Gauss–Newton blocks, the shared backbone of the L-BFGS preconditioner and Ipopt's Hessian,
// against finite differences, for every property of the registry in every law it allows.
// GN = Σ_e w_e U″(δ_e) ∇δ_e ∇δ_eᵀ (+ the springs' tension part w_e U′ ∇²δ_e where U′ > 0, + the
// global terms' rank-one parts). Where every δ_e = 0 the
// exact Hessian Σ w (U″ ∇δ∇δᵀ + U′ ∇²δ) is GN itself (U′(0) = 0), so GN is checked against the
// central-difference Hessian of the analytic gradient there; bending, whose δ is not 0 at any
// closed reference, is checked against ∇δ_j from central differences of its measure instead.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

#include "energy/gradient_check.h"
#include "energy/measures.h"
#include "solver/block_assembly.h"
#include "solver/preconditioner.h"
#include "solver/sparse_factor.h"
#include "support_dense_sink.h"
#include "support_meshes.h"

#ifdef RBC_HAVE_CHOLMOD
#include <SuiteSparse_config.h>
#endif

using namespace rbc;

namespace {

std::vector<double> gauss_newton(energy::Model& model, const std::vector<double>& x) {
  const int n = model.dimension();
  test::DenseSink sink(n);
  const auto ones = model.gauss_newton(x, sink);
  for (std::size_t k = 0; k < ones.u.size(); ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) sink.H[i * n + j] += ones.w[k] * ones.u[k][i] * ones.u[k][j];
  return sink.H;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The Hessian of U at x by central differences of the analytic gradient (h = 1e-6 µm).
std::vector<double> fd_hessian(energy::Model& model, const std::vector<double>& x) {
  const int n = model.dimension();
  std::vector<double> xp = x, xm = x, gp(n), gm(n), fd(static_cast<std::size_t>(n) * n);
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    xp[i] += h, xm[i] -= h;
    model.evaluate(xp, gp), model.evaluate(xm, gm);
    for (int r = 0; r < n; ++r) fd[r * n + i] = (gp[r] - gm[r]) / (2 * h);
    xp[i] = xm[i] = x[i];
  }
  return fd;
}

// Every global target at x's own measure (from the registry), so that every global δ is 0 there.
energy::ModelParams at_rest(energy::ModelParams p, const mesh::TriMesh& mesh, const std::vector<double>& x) {
  geometry::Geometry g(mesh);
  g.update(x, geometry::kAngles | geometry::kVolume);
  p.ade_khat = energy::AdeKhat::PerStage;
  const energy::ModelParams measured_with = p;
  for (const energy::PropertyInfo& i : energy::properties())
    if (i.make_measure) p.*i.target.member = i.make_measure(measured_with)->value(g);
  return p;
}

TEST(GaussNewton, EqualsTheHessianWhereEveryDeltaIsZero) {
  const test::PerturbedSfs m(1, 0.02, 3);  // 42 vertices; the perturbed mesh is its own reference
  for (const energy::PropertyInfo& info : energy::properties()) {
    if (info.property == energy::Property::Bending) continue;  // below
    // Zero on a smooth surface (no pair in range), so nothing to compare: test_contact.cpp checks
    // its blocks on two close sheets.
    if (info.property == energy::Property::Contact) continue;
    for (energy::LawKind law : info.laws) {
      SCOPED_TRACE(std::string(info.key) + " " + std::string(energy::law_key(law)));
      energy::ModelParams p = test::only(info.property, law);
      p.diad_smoothing = 0.05;  // the exact |θ| has no Hessian at θ = 0
      p.load_force = 1e4;       // a load is linear in x: no curvature at any force, checked at one
      energy::Model model(m.sfs.mesh, m.x, at_rest(p, m.sfs.mesh, m.x), true);
      const std::vector<double> H = gauss_newton(model, m.x), fd = fd_hessian(model, m.x);
      const double scale = law == energy::LawKind::Linear ? p.load_force : max_abs(H);
      ASSERT_GT(scale, 0);
      if (law == energy::LawKind::Linear) {
        EXPECT_EQ(max_abs(H), 0.0);
      }
      double worst = 0;
      for (std::size_t k = 0; k < H.size(); ++k) worst = std::max(worst, std::abs(H[k] - fd[k]));
      EXPECT_LT(worst / scale, 1e-6);
    }
  }
}

// Every spring stretched by the same 20 % (the reference scaled by 1.2): U′ > 0 and U″ > 0 on every
// spring, so the exact Hessian Σ w (U″ ∇δ∇δᵀ + U′ ∇²δ) is what the blocks must give, tension part
// included (without it a stretched membrane has no transverse stiffness in Ipopt's Hessian).
TEST(GaussNewton, SpringsUnderTensionCarryTheirExactHessian) {
  const test::PerturbedSfs m(1, 0.02, 3);
  std::vector<double> x = m.x;
  for (double& c : x) c *= 1.2;
  for (energy::LawKind law : energy::info(energy::Property::Spring).laws) {
    SCOPED_TRACE(std::string(energy::law_key(law)));
    energy::Model model(m.sfs.mesh, m.x, test::only(energy::Property::Spring, law), true);
    const std::vector<double> H = gauss_newton(model, x), fd = fd_hessian(model, x);
    double worst = 0;
    for (std::size_t k = 0; k < H.size(); ++k) worst = std::max(worst, std::abs(H[k] - fd[k]));
    EXPECT_LT(worst / max_abs(H), 1e-6);
  }
}

// ∇δ_j of a bending measure by central differences of δ_j itself.
template <class M>
std::vector<double> fd_delta_gradient(const M& measure, const mesh::TriMesh& mesh, std::vector<double> x, int j) {
  geometry::Geometry g(mesh);
  std::vector<double> out(x.size());
  const double h = 1e-6;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double x0 = x[i];
    x[i] = x0 + h;
    g.update(x, geometry::kAngles);
    const double up = measure.delta(g, j);
    x[i] = x0 - h;
    g.update(x, geometry::kAngles);
    out[i] = (up - measure.delta(g, j)) / (2 * h);
    x[i] = x0;
  }
  return out;
}

TEST(GaussNewton, BendingBlocksAreTheOuterProductsOfTheMeasureGradients) {
  const test::PerturbedSfs m(1, 0.02, 5);
  for (energy::LawKind law : energy::info(energy::Property::Bending).laws) {
    SCOPED_TRACE(std::string(energy::law_key(law)));
    const energy::ModelParams p =
        energy::with_element_sizes(test::only(energy::Property::Bending, law), m.sfs.mesh.num_faces());
    energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
    const int n = model.dimension(), edges = m.sfs.mesh.num_edges();
    const std::vector<double> H = gauss_newton(model, m.x);
    // The documented energies (src/energy/README.md): barrier k̂ Φ(δm), δm = (m − m0)/m_c; classic
    // (kb/2) ψ², ψ = (m − m0)√a^s. Their U″ at each δ, from the laws themselves.
    geometry::Geometry g(m.sfs.mesh);
    g.update(m.x, geometry::kAngles);
    std::vector<double> expected(H.size(), 0.0);
    const energy::Coefficient c = energy::coefficient(p, energy::Property::Bending);
    const energy::BarrierLaw barrier(energy::nonlinear_khat(p, energy::Property::Bending), c.lower, c.upper, p.n, true,
                                     p.continuation);
    for (int j = 0; j < edges; ++j) {
      std::vector<double> u;
      double w;
      if (law == energy::LawKind::Barrier) {
        const energy::EdgeCurvature measure{edges, p.m0, energy::curvature_scale(p)};
        u = fd_delta_gradient(measure, m.sfs.mesh, m.x, j);
        w = barrier(measure.delta(g, j)).d2u;
      } else {
        const energy::BendingDensity measure{edges, p.m0};
        u = fd_delta_gradient(measure, m.sfs.mesh, m.x, j);
        w = p.kb;
      }
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) expected[a * n + b] += std::max(0.0, w) * u[a] * u[b];
    }
    const double scale = max_abs(expected);
    double worst = 0;
    for (std::size_t k = 0; k < H.size(); ++k) worst = std::max(worst, std::abs(H[k] - expected[k]));
    EXPECT_LT(worst / scale, 1e-6);
  }
}

// Every property in every law it allows: analytic gradient against finite differences and the
// Taylor test, from the registry alone (a new property or law is covered without new test code;
// the contact term is zero on this smooth mesh and is checked in test_contact.cpp).
TEST(Registry, EveryPropertyInEveryLawPassesTheGradientChecks) {
  const test::PerturbedSfs m(3, 0.01, 11);
  for (const energy::PropertyInfo& info : energy::properties())
    for (energy::LawKind law : info.laws) {
      if (info.property == energy::Property::Contact) continue;  // zero here; test_contact.cpp
      SCOPED_TRACE(std::string(info.key) + " " + std::string(energy::law_key(law)));
      energy::ModelParams p = test::only(info.property, law);
      p.load_force = 1e4;
      energy::Model model(m.sfs.mesh, m.sfs.x, p, true);
      ASSERT_EQ(model.terms().size(), 1u);
      EXPECT_EQ(model.terms()[0]->law(), law);
      EXPECT_EQ(model.terms()[0]->global() != nullptr, info.global);
      const energy::GradientCheck c = energy::check_gradient(model, m.x, 0);
      EXPECT_TRUE(std::isfinite(c.energy));
      EXPECT_LT(c.fd_rel_error, 1e-6);
      if (law == energy::LawKind::Linear)  // a load: the Taylor remainder is round-off at every step
        EXPECT_TRUE(c.linear);
      else
        EXPECT_NEAR(c.taylor_slope, 2.0, 0.1);
    }
}

}  // namespace

// The full preconditioner's assembly: the blocks compressed straight into the lower triangle must
// give the matrix the blocks define (the dense sum, arrival order, the shift last: bit for bit),
// with each column's rows strictly increasing, as a factorisation expects.
TEST(BlockAssembly, CompressesTheBlocksIntoTheLowerTriangleExactly) {
  const test::PerturbedSfs m(1, 0.02, 9);
  energy::ModelParams p = test::all_terms(energy::TermForm::Nonlinear);
  p.diad_smoothing = 0.05;
  energy::Model model(m.sfs.mesh, m.x, at_rest(p, m.sfs.mesh, m.x), true);
  const int n = model.dimension();
  test::DenseSink dense(n);
  solver::BlockAssembly blocks(n / 3);
  model.gauss_newton(m.x, dense);
  model.gauss_newton(m.x, blocks);
  const double shift = 0.37;
  Eigen::SparseMatrix<double> K;
  blocks.assemble(shift, K);
  ASSERT_TRUE(K.isCompressed());
  ASSERT_EQ(K.rows(), n);
  std::vector<double> seen(static_cast<std::size_t>(n) * n, 0.0);
  for (int c = 0; c < n; ++c) {
    int previous = c - 1;
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) {
      ASSERT_GT(it.row(), previous) << "column " << c;
      previous = static_cast<int>(it.row());
      seen[it.row() * n + c] = it.value();
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j)
      EXPECT_EQ(seen[i * n + j], dense.H[i * n + j] + (i == j ? shift : 0.0)) << i << "," << j;
}

// The vertex and hinge preconditioners' matrices, rebuilt from the dense Gauss–Newton blocks by
// their rule: a 3×3 block's trace/3 where its two vertices are one or share an edge, and in the
// hinge kind where they are a hinge's two wings; anywhere else, |trace/3| on both diagonals; then
// the shift. The preconditioner forms the traces as dot products of the gradients without the
// blocks, so this is an independent sum.
void expect_traces_on_the_pattern(solver::PreconditionerKind kind) {
  const bool wings_kept = kind == solver::PreconditionerKind::Hinge;
  const test::PerturbedSfs m(1, 0.02, 9);
  energy::Model model(m.sfs.mesh, m.x, at_rest(test::all_terms(energy::TermForm::Nonlinear), m.sfs.mesh, m.x), true);
  const int n = model.dimension(), nv = n / 3;
  test::DenseSink dense(n);
  model.gauss_newton(m.x, dense);
  std::vector<char> ring(static_cast<std::size_t>(nv) * nv, 0), wing(ring.size(), 0);
  for (const mesh::Edge& e : m.sfs.mesh.edges()) {
    ring[e.v1 * nv + e.v2] = ring[e.v2 * nv + e.v1] = 1;
    wing[e.w3 * nv + e.w4] = wing[e.w4 * nv + e.w3] = 1;
  }
  const double shift = 0.37;
  std::vector<double> want(static_cast<std::size_t>(nv) * nv, 0.0);
  int outside = 0;
  for (int a = 0; a < nv; ++a) {
    want[a * nv + a] += shift;
    for (int b = 0; b <= a; ++b) {
      double t = 0;
      for (int i = 0; i < 3; ++i) t += dense.H[(3 * a + i) * n + 3 * b + i] / 3;
      if (a == b || ring[a * nv + b] || (wings_kept && wing[a * nv + b])) {
        want[a * nv + b] += t;
      } else if (t != 0) {
        ++outside;
        EXPECT_TRUE(wing[a * nv + b]) << a << "," << b;  // only a hinge couples vertices off the 1-ring
        want[a * nv + a] += std::abs(t), want[b * nv + b] += std::abs(t);
      }
    }
  }
  EXPECT_EQ(outside, wings_kept ? 0 : m.sfs.mesh.num_edges());  // every hinge couples its wings
  solver::Problem problem(model, m.x);
  solver::Preconditioner P(problem, shift, kind);
  ASSERT_EQ(P.kind(), kind);
  ASSERT_TRUE(P.rebuild(m.x));
  const Eigen::SparseMatrix<double>& K = P.matrix();
  ASSERT_EQ(K.rows(), nv);
  std::vector<double> got(want.size(), 0.0);
  for (int c = 0; c < nv; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) got[it.row() * nv + c] = it.value();
  for (int a = 0; a < nv; ++a)
    for (int b = 0; b <= a; ++b)
      EXPECT_NEAR(got[a * nv + b], want[a * nv + b], 1e-12 * std::abs(want[a * nv + a])) << a << "," << b;
}

TEST(VertexPreconditioner, KeepsEachBlocksTraceOnTheOneRingAndMovesTheRestToTheDiagonal) {
  expect_traces_on_the_pattern(solver::PreconditionerKind::Vertex);
}

TEST(HingePreconditioner, KeepsEachBlocksTraceOnTheOneRingAndTheHingesWings) {
  expect_traces_on_the_pattern(solver::PreconditionerKind::Hinge);
}

// A receiver of three parts: each records the outer products it is given. Every element term
// gives each part a contiguous third of its elements, in order, so the parts' records, one after
// the other within each term, are the calls a one-part receiver gets.
class RecordingSink final : public energy::BlockSink {
 public:
  explicit RecordingSink(int parts) : parts_(parts < 1 ? 1 : parts) {
    if (parts > 1)
      for (int p = 0; p < parts; ++p) part_.emplace_back(std::make_unique<RecordingSink>(0));
  }
  void add(int, int, const double*) override { ++blocks; }
  void add_outer(const int* vertex, const double* g, int count, double w) override {
    std::vector<double> call(vertex, vertex + count);
    call.insert(call.end(), g, g + 3 * count);
    call.push_back(w);
    calls.push_back(std::move(call));
  }
  int parts() const override { return parts_; }
  BlockSink& part(int p) override { return parts_ == 1 ? *this : *part_[p]; }
  std::vector<std::vector<double>> calls;
  int blocks = 0;
  std::vector<std::unique_ptr<RecordingSink>> part_;

 private:
  int parts_;
};

TEST(GaussNewton, EachPartOfAReceiverTakesItsOwnRangeOfEveryTermsElements) {
  const test::PerturbedSfs m(2, 0.02, 3);
  const energy::ModelParams params = at_rest(test::all_terms(energy::TermForm::Nonlinear), m.sfs.mesh, m.x);
  auto record = [&](RecordingSink& sink, unsigned mask) {
    energy::Model model(m.sfs.mesh, m.x, params, true);
    model.gauss_newton(m.x, sink, mask);
  };
  const std::size_t terms = energy::Model(m.sfs.mesh, m.x, params, true).terms().size();
  int terms_checked = 0;
  for (unsigned term = 0; term < terms; ++term) {
    RecordingSink whole(1), split(3);
    record(whole, 1u << term), record(split, 1u << term);
    if (whole.calls.empty()) continue;  // a global term: its part is the rank-one, not blocks
    std::vector<std::vector<double>> joined;
    for (const auto& p : split.part_) {
      EXPECT_FALSE(p->calls.empty()) << "term " << term;
      joined.insert(joined.end(), p->calls.begin(), p->calls.end());
    }
    EXPECT_EQ(joined, whole.calls) << "term " << term;
    EXPECT_EQ(split.calls.size(), 0u) << "term " << term;
    ++terms_checked;
  }
  EXPECT_EQ(terms_checked, 3);  // springs, bending, triangles
}

// By hand: a block given twice is summed, a vertex without blocks keeps the shift alone, and only
// the lower half of a diagonal block is stored.
TEST(BlockAssembly, SumsDuplicatesAndKeepsEveryDiagonal) {
  solver::BlockAssembly blocks(3);
  const double a[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9}, d[9] = {10, -1, -1, -1, 20, -1, -1, -1, 30};
  blocks.add(2, 0, a);
  blocks.add(1, 1, d);
  blocks.add(2, 0, a);
  Eigen::SparseMatrix<double> K;
  blocks.assemble(0.5, K);
  EXPECT_EQ(K.nonZeros(), 3 * 6 + 9);
  EXPECT_EQ(K.coeff(6, 0), 2.0);
  EXPECT_EQ(K.coeff(8, 1), 16.0);
  EXPECT_EQ(K.coeff(7, 2), 12.0);
  EXPECT_EQ(K.coeff(0, 0), 0.5);
  EXPECT_EQ(K.coeff(4, 4), 20.5);
  EXPECT_EQ(K.coeff(4, 3), -1.0);
  EXPECT_EQ(K.coeff(3, 4), 0.0);  // upper half: not stored
  EXPECT_EQ(K.coeff(8, 8), 0.5);
}

namespace {

// Lower triangle of a block-tridiagonal ring of 3×3 blocks with symmetric positive diagonal
// blocks: SPD for shift > 0 (diagonally dominant), indefinite for a large negative shift.
Eigen::SparseMatrix<double> block_ring(int vertices, double shift, double seed) {
  std::vector<Eigen::Triplet<double>> t;
  for (int v = 0; v < vertices; ++v)
    for (int i = 0; i < 3; ++i) {
      t.emplace_back(3 * v + i, 3 * v + i, 8 + shift + std::sin(seed * (v + i)));
      for (int j = 0; j < i; ++j) t.emplace_back(3 * v + i, 3 * v + j, 0.3 * std::cos(seed * (v - j)));
      const int w = (v + 1) % vertices, lo = std::min(v, w), hi = std::max(v, w);
      for (int j = 0; j < 3; ++j) t.emplace_back(3 * hi + i, 3 * lo + j, 0.5 * std::sin(seed * (3 * v + i - j)));
    }
  Eigen::SparseMatrix<double> K(3 * vertices, 3 * vertices);
  K.setFromTriplets(t.begin(), t.end());
  K.makeCompressed();
  return K;
}

}  // namespace

// The factorisation, in both storages and ordered on the block graph or the scalar one, solves
// what a dense Cholesky of the same matrix solves; a refactorisation with new values (the first
// call's analysis kept) too; an indefinite matrix is refused.
TEST(SparseFactor, SolvesLikeADenseCholeskyAndRefusesAnIndefiniteMatrix) {
  const int nv = 40, n = 3 * nv;
  Eigen::MatrixXd B(n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j) B(i, j) = std::cos(0.7 * i + j);
  for (auto storage : {solver::SparseFactor::Storage::Supernodal, solver::SparseFactor::Storage::Compact})
    for (int block : {1, 3}) {
      solver::SparseFactor f(storage, block);
      for (double seed : {0.3, 1.7}) {
        const Eigen::SparseMatrix<double> K = block_ring(nv, 0.5, seed);
        ASSERT_TRUE(f.factorize(K));
        const Eigen::MatrixXd dense = Eigen::MatrixXd(K).selfadjointView<Eigen::Lower>();
        const Eigen::MatrixXd expected = dense.llt().solve(B);
        EXPECT_LT((f.solve(B) - expected).norm(), 1e-12 * expected.norm()) << block << " " << seed;
        const Eigen::VectorXd b = B.col(1), one = f.solve(b);
        EXPECT_LT((one - expected.col(1)).norm(), 1e-12 * expected.norm());
      }
      EXPECT_FALSE(f.factorize(block_ring(nv, -30, 0.3)));
    }
}

// A factor of several MB, whose blocks CHOLMOD maps on their own (solver/cholmod_allocator.h):
// refactorised and solved twice, the residual stays at rounding. Compact storage is supernodal
// at this size, so the second factorisation gathers its values into the first one's compact copy.
TEST(SparseFactor, LargeFactorsOnMappedMemorySolveToRounding) {
  const int nv = 40000, n = 3 * nv;
  Eigen::MatrixXd B(n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j) B(i, j) = std::sin(0.3 * i - j);
  for (auto storage : {solver::SparseFactor::Storage::Supernodal, solver::SparseFactor::Storage::Compact}) {
    solver::SparseFactor f(storage, 3);
    for (double seed : {0.3, 1.7}) {
      const Eigen::SparseMatrix<double> K = block_ring(nv, 0.5, seed);
      ASSERT_TRUE(f.factorize(K));
      const Eigen::MatrixXd X = f.solve(B);
      const Eigen::MatrixXd R = K.selfadjointView<Eigen::Lower>() * X - B;
      EXPECT_LT(R.norm(), 1e-12 * B.norm()) << seed;
      // The same three columns stored row by row (the vertex preconditioner's solve, its own
      // code for compact factors from 10 000 rows): the same solution to rounding.
      using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
      const Rows b = B;
      Rows x(n, 3);
      f.solve_rows(b.data(), x.data(), n);
      EXPECT_LT((x - X).norm(), 1e-12 * X.norm()) << seed;
      // Two vectors side by side (width 6, as the Woodbury columns are solved): each one's bits.
      Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> b2(n, 6), x2(n, 6);
      b2 << b, 2 * b;
      Rows x_twice(n, 3);
      const Rows twice = 2 * b;
      f.solve_rows(twice.data(), x_twice.data(), n);
      f.solve_rows(b2.data(), x2.data(), n, 6);
      EXPECT_EQ(Rows(x2.leftCols(3)), x) << seed;
      EXPECT_EQ(Rows(x2.rightCols(3)), x_twice) << seed;
    }
    EXPECT_FALSE(f.factorize(block_ring(nv, -30, 0.3)));
  }
}

#ifdef RBC_HAVE_CHOLMOD
// The allocator SparseFactor gives SuiteSparse: large blocks keep their contents through realloc
// in both directions, and blocks that malloc made before (or beside) it are freed and grown
// safely.
TEST(CholmodAllocator, KeepsContentsAndTakesBlocksItDidNotMake) {
  solver::SparseFactor f;  // installs it
  SuiteSparse_config_struct& c = SuiteSparse_config;
  ASSERT_NE(c.malloc_func, std::malloc);
  const std::size_t big = std::size_t{3} << 20;
  auto* p = static_cast<unsigned char*>(c.malloc_func(big));
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % (std::size_t{2} << 20), 0u);  // a huge-page boundary
  for (std::size_t i = 0; i < big; ++i) p[i] = static_cast<unsigned char>(i * 7);
  p = static_cast<unsigned char*>(c.realloc_func(p, 2 * big));
  ASSERT_NE(p, nullptr);
  for (std::size_t i = 0; i < big; i += 4099) ASSERT_EQ(p[i], static_cast<unsigned char>(i * 7)) << i;
  p = static_cast<unsigned char*>(c.realloc_func(p, 1000));  // down to a malloc block
  ASSERT_NE(p, nullptr);
  for (std::size_t i = 0; i < 1000; ++i) ASSERT_EQ(p[i], static_cast<unsigned char>(i * 7)) << i;
  c.free_func(p);
  auto* zero = static_cast<unsigned char*>(c.calloc_func(big, 1));
  ASSERT_NE(zero, nullptr);
  EXPECT_EQ(*std::max_element(zero, zero + big), 0);
  c.free_func(zero);
  auto* foreign = static_cast<unsigned char*>(std::malloc(5000));
  std::memset(foreign, 42, 5000);
  foreign = static_cast<unsigned char*>(c.realloc_func(foreign, big));
  ASSERT_NE(foreign, nullptr);
  EXPECT_EQ(foreign[4999], 42);
  c.free_func(foreign);
  c.free_func(std::malloc(64));
  EXPECT_EQ(c.calloc_func(std::numeric_limits<std::size_t>::max() / 2, 4), nullptr);  // overflow refused
}
#endif

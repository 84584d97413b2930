// Parallel evaluation (util/parallel.h) gives bit-for-bit the serial result, for any thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <utility>

#include "energy/model.h"
#include "geometry/scatter_plan.h"
#include "solver/preconditioner.h"
#include "support_meshes.h"
#include "util/parallel.h"

using namespace rbc;

namespace {

struct Evaluated {
  energy::Evaluation e;
  std::vector<double> g;
};

Evaluated evaluate_with(int threads, const test::PerturbedSfs& m, energy::TermForm form) {
#if defined(_OPENMP)
  omp_set_num_threads(threads);
#endif
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(form), true);  // Geometry decides parallel here
  EXPECT_EQ(model.geometry().parallel(), threads > 1);
  Evaluated out;
  out.g.resize(model.dimension());
  out.e = model.evaluate(m.x, out.g);
  return out;
}

TEST(Parallel, EnergyAndGradientAreBitForBitIndependentOfTheThreadCount) {
#if !defined(_OPENMP)
  GTEST_SKIP() << "built without OpenMP (RBC_OPENMP=OFF)";
#endif
  const int original = parallel::max_threads();
  const test::PerturbedSfs m(5, 0.01);  // 10242 vertices: at the parallel threshold
  ASSERT_GE(m.sfs.mesh.num_vertices(), parallel::kThresholdVertices);
  for (auto form : {energy::TermForm::Classic, energy::TermForm::Nonlinear}) {
    const Evaluated one = evaluate_with(1, m, form);
    for (int threads : {2, 3}) {
      const Evaluated many = evaluate_with(threads, m, form);
      EXPECT_EQ(std::memcmp(&one.e.total, &many.e.total, sizeof(double)), 0) << threads << " threads";
      for (std::size_t i = 0; i < one.e.per_term.size(); ++i) EXPECT_EQ(one.e.per_term[i], many.e.per_term[i]);
      EXPECT_EQ(std::memcmp(one.g.data(), many.g.data(), one.g.size() * sizeof(double)), 0) << threads << " threads";
    }
  }
#if defined(_OPENMP)
  omp_set_num_threads(original);
#endif
}

// The vertex preconditioner's rule (trace/3 on the 1-ring, a wing pair's |trace/3| on both
// diagonals) summed by one receiver of one part, in the model's element order: the reference for
// the preconditioner's two-part sum.
class OnePartVertexSink final : public energy::BlockSink {
 public:
  explicit OnePartVertexSink(const mesh::TriMesh& mesh) {
    for (const mesh::Edge& e : mesh.edges()) ring_.insert({std::max(e.v1, e.v2), std::min(e.v1, e.v2)});
  }
  void add(int a, int b, const double* m) override { add_trace(a, b, (m[0] + m[4] + m[8]) / 3); }
  std::map<std::pair<int, int>, double> entries;

 private:
  void add_trace(int a, int b, double t) {
    if (a == b || ring_.count({a, b})) {
      entries[{a, b}] += t;
    } else {
      entries[{a, a}] += std::abs(t);
      entries[{b, b}] += std::abs(t);
    }
  }
  std::set<std::pair<int, int>> ring_;
};

Eigen::SparseMatrix<double> vertex_matrix_with(int threads, const test::PerturbedSfs& m, double shift) {
#if defined(_OPENMP)
  omp_set_num_threads(threads);
#endif
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(energy::TermForm::Nonlinear), true);
  solver::Problem problem(model, m.x);
  solver::Preconditioner P(problem, shift, solver::PreconditionerKind::Vertex);
  EXPECT_TRUE(P.rebuild(m.x));
  return P.matrix();
}

// From the parallel threshold the vertex preconditioner sums its blocks in two parts, one per half
// of each term's elements, on two threads if there are: the sum is that of one part to rounding,
// and the same bits on 1, 2 or 3 threads (the parts are the mesh's, not the threads').
TEST(Parallel, VertexPreconditionerSumsItsTwoPartsIndependentlyOfTheThreadCount) {
  const int original = parallel::max_threads();
  const test::PerturbedSfs m(5, 0.01);
  ASSERT_GE(m.sfs.mesh.num_vertices(), parallel::kThresholdVertices);
  const double shift = 0.37;
  const Eigen::SparseMatrix<double> one = vertex_matrix_with(1, m, shift);
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(energy::TermForm::Nonlinear), true);
  OnePartVertexSink reference(m.sfs.mesh);
  model.gauss_newton(m.x, reference);
  int checked = 0;
  for (int c = 0; c < one.cols(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(one, c); it; ++it) {
      const double want = reference.entries[{static_cast<int>(it.row()), c}] + (it.row() == c ? shift : 0.0);
      ASSERT_NEAR(it.value(), want, 1e-12 * std::abs(one.coeff(c, c))) << it.row() << "," << c;
      ++checked;
    }
  EXPECT_EQ(checked, one.nonZeros());
  for (int threads : {2, 3}) {
    const Eigen::SparseMatrix<double> many = vertex_matrix_with(threads, m, shift);
    ASSERT_EQ(many.nonZeros(), one.nonZeros());
    EXPECT_EQ(std::memcmp(one.valuePtr(), many.valuePtr(), one.nonZeros() * sizeof(double)), 0)
        << threads << " threads";
  }
#if defined(_OPENMP)
  omp_set_num_threads(original);
#endif
}

// A ring of four two-vertex elements in two chunks: chunk 0 (elements 0, 1) touches vertices 0, 1, 2
// first; chunk 1 (elements 2, 3) must defer element 2's vertex 2 and element 3's vertex 0, and
// nothing else.
TEST(ScatterPlan, DefersExactlyTheVerticesAnEarlierChunkTouches) {
  const int ring[4][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  const geometry::ScatterPlan plan(4, 4, 2, 2, [&](int e, int s) { return ring[e][s]; });
  ASSERT_EQ(plan.chunks(), 2);
  EXPECT_EQ(plan.begin(0), 0);
  EXPECT_EQ(plan.end(0), 2);
  EXPECT_EQ(plan.begin(1), 2);
  EXPECT_EQ(plan.end(1), 4);
  for (int e = 0; e < 4; ++e)
    for (int s = 0; s < 2; ++s)
      EXPECT_EQ(plan.deferred(e, s), (e == 2 && s == 0) || (e == 3 && s == 1)) << "element " << e << " slot " << s;
  const geometry::ScatterPlan one(4, 4, 2, 1, [&](int e, int s) { return ring[e][s]; });
  for (int e = 0; e < 4; ++e) EXPECT_FALSE(one.deferred(e, 0) || one.deferred(e, 1));
}

// One geometry whose thread count changes between evaluations (the parallel gradient remakes its
// chunks) still gives the one-thread gradient bit for bit.
TEST(Parallel, GradientStaysBitForBitWhenTheThreadCountChanges) {
#if !defined(_OPENMP)
  GTEST_SKIP() << "built without OpenMP (RBC_OPENMP=OFF)";
#else
  const int original = parallel::max_threads();
  const test::PerturbedSfs m(5, 0.01);
  omp_set_num_threads(2);
  energy::Model model(m.sfs.mesh, m.sfs.x, test::all_terms(energy::TermForm::Nonlinear), true);
  ASSERT_TRUE(model.geometry().parallel());
  std::vector<std::vector<double>> g;
  for (int threads : {1, 2, 4, 3, 2}) {
    omp_set_num_threads(threads);
    g.emplace_back(model.dimension());
    model.evaluate(m.x, g.back());
  }
  omp_set_num_threads(original);
  for (std::size_t k = 1; k < g.size(); ++k)
    EXPECT_EQ(std::memcmp(g[0].data(), g[k].data(), g[0].size() * sizeof(double)), 0) << "evaluation " << k;
#endif
}

}  // namespace

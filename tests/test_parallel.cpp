// Parallel evaluation (util/parallel.h) gives bit-for-bit the serial result, for any thread count.
#include <gtest/gtest.h>

#include <cstring>

#include "energy/model.h"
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

}  // namespace

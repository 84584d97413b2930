// Microbenchmarks of the hot path (issue: speed): energy and energy + gradient of each term and
// of the whole classic and nonlinear models (levels 3–7, 642 … 163 842 vertices), the
// preconditioner build and apply (levels 3–6), the vertex factorisation alone (3–7) and the
// barrier law alone, one element at a time and in batches. Each reports the cost per vertex
// (counter ns_per_vertex; the law per element), so linear scaling shows as a flat counter. Not a
// test: tools/bench/speed turns the output into the target table and the cost-vs-vertices slope.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "analysis/shape_measures.h"
#include "energy/law.h"
#include "energy/model.h"
#include "mesh/shapes.h"
#include "solver/preconditioner.h"

using namespace rbc;

namespace {

// A state away from the reference, so every law works off its minimum: the SFS with uniform noise
// of 0.01 µm at level 4 (the gradient-check state of the model tests), a fixed fraction of the
// edge at every level (halved per finer level, as the edges are), so that every level sees the
// same strains and the laws take the same paths; a fixed 0.01 µm is a sixth of an edge at level 7
// and sent a third of its springs past the table onto the closed form (log1p).
struct Case {
  mesh::Surface sfs;
  std::vector<double> x;
  explicit Case(int level) : sfs(mesh::stress_free_spheroid(level, 140, 0.94)), x(sfs.x) {
    mesh::perturb(x, 0.01 * std::ldexp(1.0, 4 - level), 7);
  }
};

const Case& case_at(int level) {
  static std::unique_ptr<Case> cases[8];
  if (!cases[level]) cases[level] = std::make_unique<Case>(level);
  return *cases[level];
}

energy::ModelParams params(energy::TermForm form, int only = -1) {
  energy::ModelParams p;
  energy::set_form(p, form);
  if (only < 0) return p;
  for (const auto& i : energy::properties())
    if (static_cast<int>(i.property) != only)
      p.set_law(i.property, energy::LawKind::Off);
    else if (i.external)  // off by default
      p.set_law(i.property, i.classic);
  return p;
}

void per_vertex(benchmark::State& state, int vertices) {
  state.counters["vertices"] = vertices;
  state.counters["ns_per_vertex"] =
      benchmark::Counter(vertices, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The nonlinear model of a case, its problem and a preconditioner of the given kind (the model and
// the problem are referred to by what follows them, so they live together).
struct Preconditioned {
  energy::Model model;
  solver::Problem problem;
  solver::Preconditioner P;
  Preconditioned(const Case& c, solver::PreconditionerKind kind)
      : model(c.sfs.mesh, c.sfs.x, params(energy::TermForm::Nonlinear), true),
        problem(model, c.x),
        P(problem, 1.0, kind) {}
};

// Args: level, form (0 classic, 1 nonlinear), term (−1: all seven), gradient (0/1).
void BM_Evaluate(benchmark::State& state) {
  const Case& c = case_at(static_cast<int>(state.range(0)));
  const auto form = static_cast<energy::TermForm>(state.range(1));
  energy::Model model(c.sfs.mesh, c.sfs.x, params(form, static_cast<int>(state.range(2))), true);
  std::vector<double> g(state.range(3) ? model.dimension() : 0);
  for (auto _ : state) benchmark::DoNotOptimize(model.evaluate(c.x, g).total);
  per_vertex(state, c.sfs.mesh.num_vertices());
}

// The self-avoidance search alone (energy and gradient of terms.contact) at levels 3–7: on the SFS
// no pair is in range, so this is the cost every evaluation pays for the grid and the candidate
// faces; a flat ns_per_vertex is the near-linear cost the term promises.
void BM_ContactSearch(benchmark::State& state) {
  const Case& c = case_at(static_cast<int>(state.range(0)));
  energy::Model model(c.sfs.mesh, c.sfs.x,
                      params(energy::TermForm::Nonlinear, static_cast<int>(energy::Property::Contact)), true);
  std::vector<double> g(model.dimension());
  for (auto _ : state) benchmark::DoNotOptimize(model.evaluate(c.x, g).total);
  per_vertex(state, c.sfs.mesh.num_vertices());
}

// The barrier law alone (the spring's limits, n = 2), 128 δ across its series radius: one element
// at a time (operator(), as the Gauss–Newton blocks call it; arg 0) and the batch in SIMD lanes
// (values, as the terms call it; arg 1). Counter: ns per element.
void BM_BarrierLaw(benchmark::State& state) {
  constexpr int kCount = 128;
  const energy::BarrierLaw law(1.0, -0.8, 1.5, 2, true);
  std::vector<double> d(kCount), u(kCount), du(kCount);
  for (int i = 0; i < kCount; ++i) d[i] = 0.19 * std::sin(0.7 * i);
  for (auto _ : state) {
    if (state.range(0)) {
      law.values(d.data(), kCount, u.data(), du.data());
    } else {
      for (int i = 0; i < kCount; ++i) {
        const energy::LawValue v = law(d[i]);
        u[i] = v.u, du[i] = v.du;
      }
    }
    benchmark::DoNotOptimize(u.data());
    benchmark::DoNotOptimize(du.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_element"] =
      benchmark::Counter(kCount, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void models(benchmark::internal::Benchmark* b) {
  b->ArgNames({"level", "form", "term", "grad"});
  for (int level = 3; level <= 7; ++level)
    for (int form : {0, 1})
      for (int grad : {0, 1}) b->Args({level, form, -1, grad});
}

void terms(benchmark::internal::Benchmark* b) {
  b->ArgNames({"level", "form", "term", "grad"});
  for (int form : {0, 1})
    for (int term = 0; term < energy::kPropertyCount; ++term)
      for (int grad : {0, 1}) b->Args({4, form, term, grad});
}

// A rebuild as the solver repeats it: the pattern's analysis, once per run, is done before the
// clock starts (timed with it, the level-6 figure was the analysis, its only iteration).
// Args: level, kind (0 vertex, 1 full); BM_HingeBuild: level.
void build(benchmark::State& state, solver::PreconditionerKind kind) {
  const Case& c = case_at(static_cast<int>(state.range(0)));
  Preconditioned p(c, kind);
  p.P.rebuild(c.x);
  for (auto _ : state) benchmark::DoNotOptimize(p.P.rebuild(c.x));
  per_vertex(state, c.sfs.mesh.num_vertices());
}

void apply(benchmark::State& state, solver::PreconditionerKind kind) {
  const Case& c = case_at(static_cast<int>(state.range(0)));
  Preconditioned p(c, kind);
  p.P.rebuild(c.x);
  std::vector<double> v(c.x), out;
  for (auto _ : state) {
    p.P.apply(v, out);
    benchmark::DoNotOptimize(out.data());
  }
  per_vertex(state, c.sfs.mesh.num_vertices());
}

void BM_PreconditionerBuild(benchmark::State& state) {
  build(state, state.range(1) ? solver::PreconditionerKind::Full : solver::PreconditionerKind::Vertex);
}
void BM_PreconditionerApply(benchmark::State& state) {
  apply(state, solver::PreconditionerKind::Vertex);
}
// The hinge kind (the vertex matrix with the hinges' wing couplings), which auto takes from
// 20 000 vertices.
void BM_HingeBuild(benchmark::State& state) {
  build(state, solver::PreconditionerKind::Hinge);
}
void BM_HingeApply(benchmark::State& state) {
  apply(state, solver::PreconditionerKind::Hinge);
}

// The vertex preconditioner's factorisation alone, of the matrix a rebuild at the benchmark state
// assembles. Args: level, backend (0: SparseFactor as built, CHOLMOD when found; 1: Eigen's
// simplicial LDLᵀ with AMD, the factorisation before CHOLMOD, as a reference in the same run).
void BM_VertexFactorisation(benchmark::State& state) {
  const Case& c = case_at(static_cast<int>(state.range(0)));
  Preconditioned p(c, solver::PreconditionerKind::Vertex);
  p.P.rebuild(c.x);
  const Eigen::SparseMatrix<double>& K = p.P.matrix();
  if (state.range(1) == 0) {
    solver::SparseFactor f(solver::SparseFactor::Storage::Compact, 1);
    f.factorize(K);  // the analysis, once per run in the solver
    for (auto _ : state) benchmark::DoNotOptimize(f.factorize(K));
  } else {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
    ldlt.analyzePattern(K);
    for (auto _ : state) {
      ldlt.factorize(K);
      benchmark::DoNotOptimize(ldlt.info());
    }
  }
  per_vertex(state, c.sfs.mesh.num_vertices());
}

// The shape measures every run folder's summary reports (thickness profile, mirror asymmetry,
// …), at levels 3–7: linear in the mesh, or the write phase of a large run grows with it.
void BM_MeasureShape(benchmark::State& state) {
  const Case& c = case_at(static_cast<int>(state.range(0)));
  geometry::Geometry g(c.sfs.mesh);
  g.update(c.x, geometry::kAngles | geometry::kVolume);
  for (auto _ : state) benchmark::DoNotOptimize(analysis::measure_shape(g, 0.002, 0).h_min);
  per_vertex(state, c.sfs.mesh.num_vertices());
}

}  // namespace

BENCHMARK(BM_MeasureShape)->ArgName("level")->DenseRange(3, 7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VertexFactorisation)
    ->ArgNames({"level", "eigen"})
    ->ArgsProduct({{3, 4, 5, 6, 7}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Evaluate)->Apply(models)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Evaluate)->Name("BM_Term")->Apply(terms)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BarrierLaw)->ArgName("batch")->Arg(0)->Arg(1);
BENCHMARK(BM_ContactSearch)->ArgName("level")->DenseRange(3, 7)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PreconditionerBuild)
    ->ArgNames({"level", "full"})
    ->Args({3, 0})
    ->Args({4, 0})
    ->Args({5, 0})
    ->Args({6, 0})
    ->Args({4, 1})
    ->Args({5, 1})
    ->Args({6, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PreconditionerApply)->ArgName("level")->DenseRange(3, 6)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HingeBuild)->ArgName("level")->DenseRange(4, 7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HingeApply)->ArgName("level")->DenseRange(4, 7)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

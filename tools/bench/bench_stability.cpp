// The eigen-solver of the stability certificate, chosen by measurement: LOBPCG preconditioned by
// the Gauss–Newton factorisation (solver/stability.h) against Spectra's matrix-free Lanczos
// (SymEigsSolver, the k smallest algebraic eigenvalues of the same projected operator, no
// preconditioner), on the discocyte at one level. Prints gradient evaluations, wall time and
// λ_min of each. Not a test: docs/stability.md quotes it.
//
// Usage: rbc_bench_stability [level (4)] [Spectra restarts (200)]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "config/scene.h"
#include "config/scene_mesh.h"
#include "solver/hessian_product.h"
#include "solver/stability.h"

#if __has_include(<Spectra/SymEigsSolver.h>)
#include <Spectra/SymEigsSolver.h>
#define RBC_HAVE_SPECTRA 1
#endif

using namespace rbc;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

#ifdef RBC_HAVE_SPECTRA
// P H P on the rigid modes' complement, for Spectra.
struct ProjectedHessian {
  using Scalar = double;
  solver::HessianProduct* H;
  Eigen::MatrixXd C;
  Eigen::Index rows() const { return C.rows(); }
  Eigen::Index cols() const { return C.rows(); }
  void perform_op(const double* x, double* y) const {
    const Eigen::Index n = rows();
    Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(x, n), hv(n);
    v -= C * (C.transpose() * v);
    H->apply(std::span<const double>(v.data(), n), std::span<double>(hv.data(), n));
    Eigen::Map<Eigen::VectorXd>(y, n) = hv - C * (C.transpose() * hv);
  }
};
#endif

}  // namespace

int main(int argc, char** argv) {
  const int level = argc > 1 ? std::atoi(argv[1]) : 4;
  const int restarts = argc > 2 ? std::atoi(argv[2]) : 200;
  const config::Scene s = config::default_scene({"mesh.level=" + std::to_string(level)});
  const config::SceneMeshes m = config::build_meshes(s);
  energy::Model model(m.reference.mesh, m.reference.x, s.model, true);
  const solver::Result r = solver::solve(model, m.start, s.solver);
  std::printf("discocyte, level %d (%d vertices): lbfgs %s, %ld evaluations, %.3f s\n", level,
              m.reference.mesh.num_vertices(), r.converged ? "converged" : "NOT converged", r.evaluations, r.wall_time);
  std::printf("%-28s %10s %10s %14s %s\n", "eigen-solver", "gradients", "seconds", "lambda_min", "");
  for (int k : {1, 2, 4}) {
    solver::StabilityOptions so;
    so.modes = k;
    const solver::Stability st = solver::certify(model, r, s.solver, so);
    std::printf("LOBPCG k = %d + %d %15ld %10.3f %14.8g %s\n", k, so.guards, st.gradient_evaluations, st.wall_time,
                st.lowest[0], st.converged ? "converged" : "NOT converged");
  }
#ifdef RBC_HAVE_SPECTRA
  const auto t = std::chrono::steady_clock::now();
  solver::Problem problem(model, r.x);
  solver::HessianProduct H(problem, r.x, ~0u, {});
  ProjectedHessian op{&H, solver::rigid_modes(r.x)};
  Spectra::SymEigsSolver<ProjectedHessian> eig(op, 1, 20);
  eig.init();
  const int found = eig.compute(Spectra::SortRule::SmallestAlge, restarts, 1e-6);
  const double lmin = found > 0 ? eig.eigenvalues()[0] : NAN;
  std::printf("%-28s %10ld %10.3f %14.8g %s\n", "Spectra Lanczos (ncv 20)", H.gradient_evaluations(), seconds_since(t),
              lmin,
              found > 0 ? "converged" : ("NOT converged after " + std::to_string(restarts) + " restarts").c_str());
#else
  std::printf("Spectra (libspectra-dev) not found at build time: no Lanczos comparison\n");
#endif
  return 0;
}

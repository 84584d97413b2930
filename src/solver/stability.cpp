#include "solver/stability.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>

#include "geometry/geometry.h"
#include "geometry/totals.h"
#include "mesh/tangential_relaxation.h"
#include "solver/hessian_product.h"
#include "solver/ipopt_solver.h"
#include "solver/kink_continuation.h"
#include "solver/lobpcg.h"
#include "solver/preconditioner.h"

namespace rbc::solver {
namespace {

// Columns of a block as flat vectors for HessianProduct.
void apply_columns(HessianProduct& H, const Eigen::MatrixXd& V, Eigen::MatrixXd& out) {
  out.resize(V.rows(), V.cols());
  for (Eigen::Index j = 0; j < V.cols(); ++j)
    H.apply(std::span<const double>(V.col(j).data(), V.rows()), std::span<double>(out.col(j).data(), V.rows()));
}

double rayleigh(HessianProduct& H, const Eigen::VectorXd& v) {
  Eigen::VectorXd hv(v.size());
  H.apply(std::span<const double>(v.data(), v.size()), std::span<double>(hv.data(), hv.size()));
  return v.dot(hv) / v.squaredNorm();
}

}  // namespace

Eigen::MatrixXd rigid_modes(const std::vector<double>& x) {
  const Eigen::Index n = static_cast<Eigen::Index>(x.size() / 3);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> X(x.data(), n, 3);
  const Eigen::RowVector3d c = X.colwise().mean();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3 * n, 6);
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Vector3d r = (X.row(v) - c).transpose();
    for (int a = 0; a < 3; ++a) {
      M(3 * v + a, a) = 1;
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(a).cross(r);  // rotation about axis a
      M.block<3, 1>(3 * v, 3 + a) = e;
    }
  }
  return orthonormal_columns(M);
}

Stability certify(energy::Model& model, const Result& r, const Options& o, const StabilityOptions& so) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<double>& x = r.x;
  Stability s;
  s.method = std::string("LOBPCG (k = ") + std::to_string(so.modes) + " + " + std::to_string(so.guards) +
             ") on central differences of the analytic gradient, preconditioned by the full Gauss–Newton " +
             SparseFactor::backend();
  // Under an exact-|θ| DIAD term, the hinges at its corner are held flat (see the header). The
  // others bound the difference step, and the width of a corner smoothing that makes the products
  // linear: with the exact |θ|, a held hinge's θ still moves at second order along a step, and
  // wherever that crosses zero its sign(θ) ∇²θ term flips with the direction v (measured on the
  // extremes matrix's Ipopt runs with 24–108 corner hinges: the fresh product of LOBPCG's own
  // converged vector had residual 4.5 where LOBPCG's running one said 0.11, and 13 runs stopped
  // unconverged at 300 iterations). Inside the width w the corner is the kink continuation's
  // quartic (slope 0 at θ = 0); each held hinge's pull is its fitted multiplier μ_j instead.
  std::vector<int> corner;
  double smallest_length_angle = std::numeric_limits<double>::infinity(),
         smallest_angle = std::numeric_limits<double>::infinity();
  if (exact_diad(model)) {
    Problem probe(model, x);
    const geometry::Geometry& g = probe.geometry_at(x, geometry::kAngles);
    for (int j = 0; j < model.mesh().num_edges(); ++j) {
      const double t = std::abs(g.angle(j));
      if (t < geometry::kCornerAngle) {
        corner.push_back(j);
      } else {
        smallest_length_angle = std::min(smallest_length_angle, t * g.length(j));
        smallest_angle = std::min(smallest_angle, t);
      }
    }
  }
  s.corner_hinges = static_cast<int>(corner.size());
  std::optional<energy::Model> smoothed;
  const double width = std::min(1e-3, smallest_angle / 2);
  if (!corner.empty() && width > 2 * geometry::kCornerAngle) {
    energy::ModelParams p = model.params();
    p.diad_corner = width;
    smoothed.emplace(model.with_params(p));
    s.corner_smoothing = width;
  }
  energy::Model& used = smoothed ? *smoothed : model;
  Problem problem(used, x);
  // A fluid membrane (the regulariser ran) has no tangential stiffness and was not made
  // stationary along the surface: its certificate is taken in the normal frame, where the
  // minimiser's stop rule holds (solver/regularisation.h).
  if (r.regularisation.used) problem.set_normal_frame(mesh::vertex_normals(model.mesh(), x));
  s.normal_frame = r.regularisation.used;
  std::vector<energy::Property> held;
  unsigned mask = ~0u;
  if (r.constrained) {
    held = held_measures(o);
    const auto& terms = model.terms();
    for (std::size_t i = 0; i < terms.size(); ++i)
      for (energy::Property p : held)
        if (terms[i]->property() == p) mask &= ~(1u << i);
    for (energy::Property p : held) s.held.emplace_back(energy::property_key(p));
  }
  HessianProduct H(problem, x, mask, held, corner);
  // A difference step that moves no other hinge's θ across zero: |Δθ| ≲ 4h/l ≤ |θ|/10.
  if (exact_diad(model)) H.set_step(std::min(H.step(), smallest_length_angle / 40));
  // The space searched: orthogonal to the rigid modes, the held measures' gradients and the held
  // hinges' ∇θ.
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  std::vector<Eigen::VectorXd> held_directions;
  for (const auto& g : H.held_gradients()) held_directions.push_back(Eigen::Map<const Eigen::VectorXd>(g.data(), n));
  Eigen::MatrixXd C = rigid_modes(x);
  s.rigid_modes_removed = static_cast<int>(C.cols());
  if (s.normal_frame) {
    for (Eigen::Index c = 0; c < C.cols(); ++c) problem.project(std::span<double>(C.col(c).data(), n));
  }
  C.conservativeResize(n, C.cols() + static_cast<Eigen::Index>(held_directions.size()));
  for (std::size_t k = 0; k < held_directions.size(); ++k) C.col(s.rigid_modes_removed + k) = held_directions[k];
  C = orthonormal_columns(C);

  // The full factor is most of a large mesh's certificate (level 7: tens of seconds), so it is named.
  if (so.progress)
    so.progress("certificate: factorising the full Gauss–Newton matrix (" + std::to_string(n) + " rows)");
  Preconditioner pre(problem, o.sigma, PreconditionerKind::Full);
  const bool have_pre = pre.rebuild(x);
  auto precondition = [&](const Eigen::MatrixXd& R, Eigen::MatrixXd& W) {
    pre.apply(R, W);
    for (Eigen::Index j = 0; j < W.cols(); ++j) problem.project(std::span<double>(W.col(j).data(), n));
  };
  // The preconditioner restricted to the complement of C, T_C = T − TC (CᵀTC)⁻¹ CᵀT: T_C R solves
  // the Gauss–Newton system with the C-directions held, where LOBPCG's own cut of the C-part off
  // T R is not a solve. Measured on five extremes-matrix Ipopt states with 40–108 corner hinges
  // held: 107 LOBPCG iterations in all against 117 with the cut alone (the level-4 discocyte,
  // C = the rigid modes: 11 either way); its cost is one solve with C's columns.
  Eigen::MatrixXd TC;
  Eigen::LDLT<Eigen::MatrixXd> CTC;
  if (have_pre) {
    precondition(C, TC);
    CTC.compute(C.transpose() * TC);
  }
  auto T = [&](const Eigen::MatrixXd& R, Eigen::MatrixXd& W) {
    if (!have_pre) {
      W = R;
      return;
    }
    precondition(R, W);
    W -= TC * CTC.solve(C.transpose() * W);
  };
  auto A = [&](const Eigen::MatrixXd& V, Eigen::MatrixXd& AV) {
    // P H P with P the projector off C (V is already orthogonal to C; H V need not be).
    apply_columns(H, V, AV);
    AV -= C * (C.transpose() * AV);
  };

  std::mt19937_64 rng(12345);  // a fixed start: the same state gives the same certificate
  std::normal_distribution<double> normal;
  Eigen::MatrixXd X0(n, so.modes + so.guards);
  for (Eigen::Index j = 0; j < X0.size(); ++j) X0.data()[j] = normal(rng);
  for (Eigen::Index j = 0; j < X0.cols(); ++j) problem.project(std::span<double>(X0.col(j).data(), n));
  const double scale = std::abs(rayleigh(H, X0.col(0)));
  // The start: three steps of inverse iteration with T ≈ ∇²L⁻¹ on the random block, which turn
  // it towards the low end of the spectrum for three block solves and no gradient (the level-4
  // discocyte: 8 LOBPCG iterations and 60 gradients against 11 and 78 from the random block;
  // more steps gave no fewer). The scale above is the random block's, a typical eigenvalue.
  for (int step = 0; step < 3; ++step) {
    Eigen::MatrixXd W;
    T(X0, W);
    X0 = orthonormal_columns(W);
  }

  LobpcgOptions lo;
  lo.max_iterations = so.max_iterations;
  lo.tolerance = so.residual_tolerance;
  lo.floor = 1e-8 * scale;
  lo.wanted = so.modes;
  if (so.progress)
    lo.progress = [&](int iteration, double lowest, double worst) {
      char line[160];
      std::snprintf(line, sizeof line, "certificate: LOBPCG iteration %d, λ₁ %.6g ε/µm², residual %.3g × its bound",
                    iteration + 1, lowest, worst);
      so.progress(line);
    };
  const LobpcgResult e = lobpcg(A, T, C, X0, lo);
  s.iterations = e.iterations;
  s.converged = e.converged;
  s.lowest.assign(e.values.data(), e.values.data() + e.values.size());
  const double vertex_area = geometry::total_area(model.mesh(), x) / model.mesh().num_vertices();
  for (double l : s.lowest) s.lowest_per_area.push_back(l / vertex_area);
  s.residuals.assign(e.residuals.data(), e.residuals.data() + e.residuals.size());
  s.finite = e.values.allFinite() && e.vectors.allFinite();

  // The eigenvalue's uncertainty: its Rayleigh quotient with twice the difference step.
  const Eigen::VectorXd soft = e.vectors.col(0);
  HessianProduct coarse(problem, x, mask, held, corner);
  coarse.set_step(2 * H.step());
  const double drift = std::abs(rayleigh(coarse, soft) - e.values[0]);
  s.tolerance = std::max(10 * drift, 1e-8 * scale);
  s.step = H.step();
  const double lmin = e.values[0];
  s.equilibrium = r.converged;
  // A Ritz value bounds the lowest eigenvalue from above, so λ₁ < −tolerance proves a saddle even
  // before LOBPCG has converged; a minimum needs the converged λ₁.
  s.verdict = !s.finite || !r.converged           ? "undecided"
              : lmin < -s.tolerance               ? "saddle"
              : e.converged && lmin > s.tolerance ? "minimum"
                                                  : "undecided";

  s.softest_mode.assign(soft.data(), soft.data() + n);
  double largest = 0;
  for (Eigen::Index v = 0; v < n / 3; ++v) largest = std::max(largest, soft.segment<3>(3 * v).norm());
  if (largest > 0)
    for (double& c : s.softest_mode) c /= largest;
  s.gradient_evaluations = H.gradient_evaluations() + coarse.gradient_evaluations();
  s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.computed = true;
  return s;
}

}  // namespace rbc::solver

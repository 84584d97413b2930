#pragma once
// The model of a scene: the list of terms it switches on, evaluated on one shared geometry.
// Absent terms are never built, so they cost nothing; the geometry computes only what the
// present terms need, once per evaluation, and one chain-rule pass gives the gradient.
#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "energy/registry.h"

namespace rbc::energy {

struct Evaluation {
  double total = 0;
  // Same order as Model::terms() (at most one per property, so no allocation per evaluation); the entries
  // past terms().size() stay 0.
  std::array<double, kPropertyCount> per_term{};
  bool feasible = true;  // false: some element outside its limits (pure laws only)
  Violation violation;
  // Some element lay on its law's continuation: a line search must then check the limits
  // (Problem::worst_limit); otherwise none can be past one.
  bool continued = false;
};

class Model {
 public:
  /// Terms from `p`; per-element references are taken from `reference_x` (the stress-free mesh).
  /// continued = true gives the line-search-safe laws (C² continuation beyond p.continuation of each limit).
  Model(const mesh::TriMesh& mesh, std::span<const double> reference_x, const ModelParams& p, bool continued);

  /// The same model with the pure (continued = false) or continued laws.
  Model with_continuation(bool continued) const { return Model(mesh_, reference_, params_, continued); }
  /// The same mesh and references with other parameters (e.g. another volume target).
  Model with_params(const ModelParams& p) const { return Model(mesh_, reference_, p, continued_); }
  /// The stress-free coordinates the per-element references were taken from.
  const std::vector<double>& reference() const { return reference_; }
  bool continued() const { return continued_; }

  const std::vector<std::unique_ptr<Term>>& terms() const { return terms_; }
  const ModelParams& params() const { return params_; }
  const mesh::TriMesh& mesh() const { return mesh_; }
  int dimension() const { return 3 * mesh_.num_vertices(); }

  /// Energy at x; if grad is non-empty (size 3·#V) it is overwritten with ∇U.
  /// only_term ≥ 0 restricts the evaluation to that term (index into terms()).
  Evaluation evaluate(std::span<const double> x, std::span<double> grad = {}, int only_term = -1);
  /// The same over the terms whose bit is set in `mask` (bit i: terms()[i]).
  Evaluation evaluate_masked(std::span<const double> x, std::span<double> grad, unsigned mask);

  /// The Gauss–Newton approximation of ∇²U at x: the element terms' blocks go to `local`, and
  /// each global term gives one rank-one part w_k u_k u_kᵀ (u_k = ∇δ_k), returned. Shared by the
  /// L-BFGS preconditioner and Ipopt's Hessian.
  struct RankOnes {
    std::vector<std::vector<double>> u;
    std::vector<double> w;
  };
  RankOnes gauss_newton(std::span<const double> x, BlockSink& local, unsigned mask = ~0u);
  /// The terms' curvature beyond Gauss–Newton (Term::curvature), where a term states it.
  void curvature(std::span<const double> x, BlockSink& local, unsigned mask = ~0u);
  /// The smallest of the terms' step bounds at x (Term::step_bound; +inf when none has one).
  double step_bound(std::span<const double> x);

  /// The geometry of the last evaluation (for measures and diagnostics).
  const geometry::Geometry& geometry() const { return geom_; }
  unsigned needs() const { return needs_; }

 private:
  const mesh::TriMesh& mesh_;
  std::vector<double> reference_;
  ModelParams params_;
  bool continued_;
  std::vector<std::unique_ptr<Term>> terms_;
  unsigned needs_ = 0;
  geometry::Geometry geom_;
  geometry::Adjoint adj_;
};

}  // namespace rbc::energy

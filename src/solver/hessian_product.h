#pragma once
// Products of the Hessian with a vector, v ↦ ∇²L(x) v, by central differences of the analytic
// gradient: (∇L(x + hv) − ∇L(x − hv)) / 2h, with v scaled to ‖v‖∞ = 1 and h = 1e-5 l̄. Two
// gradient evaluations per product, for every term the model has, with no Hessian code per term.
// Its error is O(h²) from the third derivatives plus the gradient's rounding over h; measured
// against the exact Hessian of the vertex bending (tests/test_stability.cpp) it is 1.2e-10 of the
// largest entry.
//
// L is the energy U itself (the penalty form), or for a constrained equilibrium (Ipopt: A and V
// held) its Lagrangian U − Σ λ_k Q_k with the multipliers fitted by least squares to
// ∇U = Σ λ_k ∇Q_k at x, so that only the Hessian's restriction to the constraints' tangent space is
// meaningful (stability.h projects onto it). Hinge angles held at θ_j = 0 (the DIAD corner) enter
// the same way, as constraints θ_j with multipliers μ_j fitted together with the λ_k (minimum
// norm, since flat hinges' ∇θ can be dependent): their curvature −μ_j ∇²θ_j is part of ∇²L.
#include <span>
#include <vector>

#include "solver/problem.h"

namespace rbc::solver {

class HessianProduct {
 public:
  /// At x, over the terms in `mask`; `held`: the global measures held as constraints, `hinges`:
  /// the hinges whose angle is held (either may be empty).
  HessianProduct(Problem& problem, std::vector<double> x, unsigned mask, std::vector<energy::Property> held,
                 std::vector<int> hinges = {});
  /// out = ∇²L v (3·#V each).
  void apply(std::span<const double> v, std::span<double> out);
  /// The held measures' gradients at x, then the held hinges' ∇θ_j (columns of 3·#V), in the order given.
  const std::vector<std::vector<double>>& held_gradients() const { return held_gradients_; }
  const std::vector<double>& x() const { return x_; }
  double step() const { return h_; }
  /// The difference step h (µm, for a unit ‖v‖∞); 1e-5 l̄ unless set.
  void set_step(double h) { h_ = h; }
  long gradient_evaluations() const { return evaluations_; }

 private:
  void lagrangian_gradient(std::span<const double> y, std::vector<double>& out);
  Problem& problem_;
  std::vector<double> x_;
  unsigned mask_;
  std::vector<const energy::GlobalMeasure*> held_;
  std::vector<std::vector<double>> held_gradients_;
  std::vector<int> hinges_;
  std::vector<double> lambda_, mu_;  // multipliers of the held measures and hinge angles
  double h_;
  long evaluations_ = 0;
  std::vector<double> y_, plus_, minus_, work_;
};

/// The dense finite-difference Hessian (3·#V square, symmetrised), column by column from apply():
/// for tests and small meshes only.
std::vector<double> dense_hessian(HessianProduct& H);

}  // namespace rbc::solver

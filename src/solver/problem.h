#pragma once
// The problem every solver works on: one model on flat 3·#V coordinates. It owns the current
// point, counts every energy evaluation, keeps the last one (a repeat at the same point is free
// and not counted), answers geometric questions at any point from the geometry already computed
// there when it can, and offers the global measures both as penalty terms of the energy and as
// constraints (Ipopt holds A and V fixed through the same measures the penalty terms use).
// lbfgs, nlopt, ipopt and verlet, the preconditioner and the target stages call nothing else.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "energy/model.h"

namespace rbc::solver {

class Problem {
 public:
  /// Starts at x0. The model must outlive the problem.
  Problem(energy::Model& model, std::vector<double> x0);

  const energy::Model& model() const { return *model_; }
  energy::Model& model() { return *model_; }
  const mesh::TriMesh& mesh() const { return model_->mesh(); }
  const energy::ModelParams& params() const { return model_->params(); }
  int dimension() const { return model_->dimension(); }

  /// Puts `m` (the same mesh and references) in place of the model and returns the one it
  /// replaces; counts and history go on. The kink continuation (solver/kink_continuation.h)
  /// minimises smoothed twins of the model in turn this way.
  energy::Model& swap_model(energy::Model& m);

  /// The current point: the start until a solver moves it.
  const std::vector<double>& x() const { return x_; }
  void set_x(std::vector<double> x);

  /// U at x over the terms in `mask` (bit i: model().terms()[i]) and ∇U into grad (resized to
  /// 3·#V). Counted, except a repeat of the last evaluation, which is returned as it was.
  const energy::Evaluation& evaluate(std::span<const double> x, std::vector<double>& grad, unsigned mask = ~0u);
  /// Restricts every vertex to move along a fixed unit normal (3·#V; empty: free again): from
  /// then on evaluate() returns the gradient's normal components n_v (n_v·∇_v U) and project()
  /// maps a step onto them. This is the problem a fluid membrane's cycles minimise
  /// (regularisation.h): its energy has no tangential stiffness, so tangential steps only drift.
  void set_normal_frame(std::vector<double> normals);
  /// Under a normal frame, also keeps every step out of the rigid motions as the frame can make
  /// them (the normal components n_v (n_v·r(x_v)) of the three translations and three rotations
  /// about the centroid of x): they are not rigid there but rigid motions plus a tangential shear
  /// of the mesh, and the energy's slope along them is the mesh's net tangential force and torque,
  /// discretisation artefacts of a fluid membrane. A cycle that followed them sheared its mesh until
  /// triangles collapsed (regularisation.h). A rotation the frame cannot make (about an axis of
  /// symmetry: normal part below a tenth of the rigid field) is not held.
  void hold_rigid_modes(std::span<const double> x);
  /// v ← its projection onto the normals, minus its part along the held rigid modes; unchanged
  /// without a frame.
  void project(std::span<double> v) const;
  /// The held rigid modes (orthonormal, 3·#V each; empty unless hold_rigid_modes ran): Ipopt
  /// holds them as linear constraints, so that its steps stay where lbfgs's do.
  const std::vector<std::vector<double>>& held_modes() const { return held_; }
  /// ‖Q Qᵀ Π v‖∞: the part of v that project() removes along the held rigid modes (0 without).
  double held_part(std::span<const double> v) const;
  /// The normal frame's unit normals (3·#V), empty without one.
  std::span<const double> normal_frame() const { return normals_; }
  long evaluations() const { return evaluations_; }
  /// Counts evaluations made on another problem (a target stage, a resumed run's past) into this one.
  void add_evaluations(long n) { evaluations_ += n; }

  /// The geometry at x with at least the quantities in `needs` (geometry::Needs bits).
  const geometry::Geometry& geometry_at(std::span<const double> x, unsigned needs);
  /// The part of e from terms linear in x (a load's −F S): defined up to a constant and possibly
  /// far larger than the rest, so relative tests of progress must leave it out.
  double linear_energy(const energy::Evaluation& e) const;
  /// Σ |U_i| over the other terms: the scale "relative" refers to.
  double membrane_energy(const energy::Evaluation& e) const;
  /// The element or global property closest to a limit at x (largest δ/limit over every term).
  struct WorstLimit {
    double fraction = 0;
    std::string term;
  };
  WorstLimit worst_limit(std::span<const double> x);
  /// Mean edge length l̄ at x.
  double mean_length(std::span<const double> x);

  /// A global measure Q (A, V, ΔA, ΔA′), whether or not its term is on, and its value and
  /// gradient at x: the constraints of a constrained formulation.
  const energy::GlobalMeasure& global_measure(energy::Property p);
  double measure_value(const energy::GlobalMeasure& q, std::span<const double> x);
  void measure_gradient(const energy::GlobalMeasure& q, std::span<const double> x, std::span<double> out);

  /// The Gauss–Newton approximation of ∇²U at x (energy::Model::gauss_newton): shared by the
  /// L-BFGS preconditioner and Ipopt's Hessian.
  energy::Model::RankOnes gauss_newton(std::span<const double> x, energy::BlockSink& local, unsigned mask = ~0u);
  /// What the terms that state it add beyond Gauss–Newton (energy::Model::curvature).
  void curvature(std::span<const double> x, energy::BlockSink& local, unsigned mask = ~0u);
  /// The longest step a·d from x that moves no vertex further than the terms allow
  /// (energy::Model::step_bound); +inf when no term bounds steps.
  double longest_step(std::span<const double> x, const std::vector<double>& d);

 private:
  energy::Model* model_;
  std::vector<double> x_;
  long evaluations_ = 0;
  // The last evaluation.
  std::vector<double> last_x_, last_grad_;
  unsigned last_mask_ = 0;
  bool have_last_ = false;
  energy::Evaluation last_;
  std::vector<double> normals_;            // the normal frame, if any
  std::vector<std::vector<double>> held_;  // orthonormal held rigid modes of the frame, if any
  geometry::Geometry geom_;                // for points the model's own geometry is not at
  std::vector<std::unique_ptr<energy::GlobalMeasure>> measures_;
};

}  // namespace rbc::solver
